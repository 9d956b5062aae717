// The subcommands of `nlos`. Each returns the process exit status and throws InputError for
// bad input (main turns that into one line on stderr and status 2).
#pragma once

#include <string>
#include <vector>

namespace nlos::cli {

int run_reconstruct(const std::vector<std::string>& args);
int run_info(const std::vector<std::string>& args);
int run_deconv(const std::vector<std::string>& args);
int run_simulate(const std::vector<std::string>& args);
int run_metrics(const std::vector<std::string>& args);
int run_devices(const std::vector<std::string>& args);

extern const char* const kReconstructUsage;
extern const char* const kInfoUsage;
extern const char* const kDeconvUsage;

}  // namespace nlos::cli
