// Helpers shared by the test programs: where the measured data live, scratch folders, and
// running the nlos executable as a user would.
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace nlos::test {

// ../shared/data beside the project root, or $NLOS_SHARED_DATA; empty if absent.
std::string shared_data_dir();
std::string shared_file(const std::string& name);  // shared_data_dir() + "/" + name

// A fresh empty folder under the system temp dir, removed at process exit.
std::string scratch_dir(const std::string& tag);

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};
// Runs a program with the given arguments (each shell-quoted), capturing stdout and stderr.
CommandResult run_program(const std::string& exe, const std::vector<std::string>& args);
// Runs build/bin/nlos.
CommandResult run_nlos(const std::vector<std::string>& args);

// Number of regular files below `dir` (0 if it does not exist).
int count_files(const std::string& dir);

}  // namespace nlos::test

#define REQUIRE_SHARED_DATA()                                                                     \
  do {                                                                                            \
    if (nlos::test::shared_data_dir().empty())                                                    \
      GTEST_SKIP() << "../shared/data (measured captures) not found; set NLOS_SHARED_DATA";       \
  } while (0)
