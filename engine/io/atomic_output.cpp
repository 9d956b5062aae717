#include "io/atomic_output.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "core/errors.hpp"

namespace nlos {
namespace fs = std::filesystem;

OutputFolder::OutputFolder(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw InputError(dir + ": output path exists and is not a folder");
  } else {
    // Remember the first level we create so that a failed run can remove it again.
    fs::path missing = fs::absolute(dir, ec);
    fs::path top;
    for (fs::path p = missing; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
      top = p;
      if (p == p.parent_path()) break;
    }
    if (!fs::create_directories(dir, ec) || ec)
      throw InputError(dir + ": cannot create output folder (" + ec.message() + ")");
    created_dir_ = true;
    dir_ = dir;
    created_top_ = top.string();
  }
  const std::string probe = (fs::path(dir) / (".nlos-write-test-" + std::to_string(::getpid()))).string();
  {
    std::ofstream test(probe);
    if (!test) {
      discard();
      throw InputError(dir + ": output folder is not writable");
    }
  }
  std::remove(probe.c_str());
}

OutputFolder::~OutputFolder() {
  if (!committed_) discard();
}

std::string OutputFolder::stage(const std::string& name) {
  const fs::path final_path = fs::path(dir_) / name;
  const fs::path temp = fs::path(dir_) / ("." + name + ".tmp-" + std::to_string(::getpid()));
  staged_.emplace_back(temp.string(), final_path.string());
  return temp.string();
}

std::vector<std::string> OutputFolder::commit() {
  std::vector<std::string> finals;
  for (const auto& [temp, final_path] : staged_) {
    std::error_code ec;
    if (!fs::exists(temp, ec)) throw InputError(final_path + ": output was never written");
  }
  for (const auto& [temp, final_path] : staged_) {
    std::error_code ec;
    fs::rename(temp, final_path, ec);
    if (ec) throw InputError(final_path + ": cannot move output into place (" + ec.message() + ")");
    finals.push_back(final_path);
  }
  committed_ = true;
  return finals;
}

void OutputFolder::discard() noexcept {
  std::error_code ec;
  for (const auto& staged : staged_) fs::remove(staged.first, ec);
  staged_.clear();
  if (created_dir_ && !created_top_.empty()) {
    // Remove the folders this object created, innermost first, only while they are empty.
    for (fs::path p = fs::absolute(dir_, ec); !p.empty(); p = p.parent_path()) {
      if (!fs::is_empty(p, ec) || ec) break;
      fs::remove(p, ec);
      if (p == fs::path(created_top_) || ec) break;
    }
  }
}

}  // namespace nlos
