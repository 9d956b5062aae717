#include "test_support.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace nlos::test {
namespace fs = std::filesystem;

std::string shared_data_dir() {
  if (const char* env = std::getenv("NLOS_SHARED_DATA"))
    if (fs::is_directory(env)) return env;
  const fs::path p = fs::path(NLOS_SOURCE_DIR) / ".." / "shared" / "data";
  return fs::is_directory(p) ? fs::canonical(p).string() : std::string();
}

std::string shared_file(const std::string& name) { return shared_data_dir() + "/" + name; }

namespace {
struct ScratchRegistry {
  std::vector<fs::path> dirs;
  ~ScratchRegistry() {
    std::error_code ec;
    for (const auto& d : dirs) fs::remove_all(d, ec);
  }
};
ScratchRegistry& registry() {
  static ScratchRegistry r;
  return r;
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

std::string scratch_dir(const std::string& tag) {
  std::random_device rd;
  const fs::path p = fs::temp_directory_path() /
                     ("nlos-test-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  fs::create_directories(p);
  registry().dirs.push_back(p);
  return p.string();
}

CommandResult run_nlos(const std::vector<std::string>& args) { return run_program(NLOS_EXE, args); }

CommandResult run_program(const std::string& exe, const std::vector<std::string>& args) {
  const std::string dir = scratch_dir("cmd");
  std::string cmd = quote(exe);
  for (const auto& a : args) cmd += " " + quote(a);
  cmd += " >" + quote(dir + "/out") + " 2>" + quote(dir + "/err") + " </dev/null";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(fs::path(dir) / "out");
  r.err = slurp(fs::path(dir) / "err");
  return r;
}

int count_files(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return 0;
  int n = 0;
  for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator(); ++it)
    n += it->is_regular_file();
  return n;
}

}  // namespace nlos::test
