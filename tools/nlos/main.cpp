// nlos: confocal non-line-of-sight reconstruction from the command line.
#include <cstring>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "commands.hpp"
#include "core/errors.hpp"

namespace {

const char* const kUsage =
    "nlos - confocal non-line-of-sight reconstruction\n"
    "\n"
    "Usage: nlos COMMAND [ARGS]\n"
    "\n"
    "Commands:\n"
    "  reconstruct INPUT --out DIR [--method lct|fk] [flags]\n"
    "                   reconstruct the hidden volume; writes volume.npy, front/top/side/depth\n"
    "                   PNGs and report.json into DIR\n"
    "  deconv INPUT --out DIR [--deconv sbl|rl|tikhonov] [--irf SPEC]\n"
    "                   restore the transients (gating, background, deconvolution); writes\n"
    "                   restored.npy, transients.png and report.json\n"
    "  simulate --scene SPEC --out FILE.mat [flags]\n"
    "                   simulate a noisy capture with ground truth (albedo, depth, clean cubes)\n"
    "  metrics [--truth ALBEDO.npy --volume NAME=VOLUME.npy ...] [--truth-cube C.npy --cube NAME=C.npy --pixel X,Y ...]\n"
    "                   image and transient quality against ground truth; table and JSON\n"
    "  devices          the Vulkan devices (type, memory and the limits that matter here)\n"
    "  info FILE|IRF    describe a capture (format, shape, bin width, counts, where the echoes\n"
    "                   are) or an instrument response (a file, or gauss:/emg: with its rise and fall)\n"
    "\n"
    "Run 'nlos COMMAND --help' for the flags of a command.\n"
    "Exit status: 0 success, 2 bad input (one line on stderr names it), 1 internal error.\n";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << kUsage;
    return args.empty() ? 2 : 0;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  try {
    if (command == "reconstruct") return nlos::cli::run_reconstruct(args);
    if (command == "info") return nlos::cli::run_info(args);
    if (command == "deconv") return nlos::cli::run_deconv(args);
    if (command == "simulate") return nlos::cli::run_simulate(args);
    if (command == "metrics") return nlos::cli::run_metrics(args);
    if (command == "devices") return nlos::cli::run_devices(args);
    throw nlos::InputError("unknown command '" + command +
                           "' (expected reconstruct, deconv, simulate, metrics, devices or info; see nlos --help)");
  } catch (const nlos::InputError& e) {
    std::cerr << "nlos: error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "nlos: error: out of memory (the capture is too large for this machine; bin or crop it)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "nlos: internal error: " << e.what() << "\n";
    return 1;
  }
}
