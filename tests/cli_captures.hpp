// Captures and checks shared by the command-line tests (test_cli, test_cli_sbl): a small
// simulated scene, and flags of `nlos deconv` refused as the bad-input rule asks.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "test_support.hpp"

namespace nlos::test {

// A small simulated scene shared by the workflow tests: simulate -> deconv / reconstruct -> metrics.
inline std::string simulated_capture(const std::string& dir) {
  const auto r = run_nlos({"simulate", "--scene", "letter:T,depth=0.35,size=0.4", "--grid", "16", "--bins", "256",
                           "--wall-width", "0.3", "--irf", "gauss:200", "--photons", "1e5", "--out", dir + "/t.mat"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dir + "/t.mat";
}

// `nlos deconv CAPTURE FLAG VALUE` is refused for each of `values`: exit 2, one line naming
// the flag, and nothing written.
inline void expect_deconv_flag_refused(const std::string& capture, const std::string& dir, const std::string& flag,
                                       const std::vector<std::string>& values) {
  for (const std::string& bad : values) {
    const auto refused = run_nlos({"deconv", capture, "--" + flag, bad, "--out", dir + "/bad"});
    EXPECT_EQ(refused.exit_code, 2) << bad;
    EXPECT_NE(refused.err.find(flag), std::string::npos) << refused.err;
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/bad")) << "nothing written";
  }
}

// Each `nlos deconv CAPTURE FLAGS...` of `refusals` (its flags, and what its one line must
// say) is refused: exit 2, one line, and nothing written.
using DeconvRefusals = std::vector<std::pair<std::vector<std::string>, std::string>>;
inline void expect_deconv_refusals(const std::string& capture, const std::string& dir, const DeconvRefusals& refusals) {
  for (const auto& [flags, message] : refusals) {
    std::vector<std::string> args = {"deconv", capture, "--out", dir + "/bad"};
    args.insert(args.end(), flags.begin(), flags.end());
    const auto refused = run_nlos(args);
    EXPECT_EQ(refused.exit_code, 2) << flags.back();
    EXPECT_NE(refused.err.find(message), std::string::npos) << refused.err;
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/bad")) << "nothing written";
  }
}

}  // namespace nlos::test
