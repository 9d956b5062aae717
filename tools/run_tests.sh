#!/usr/bin/env bash
# Sets up, builds and runs every test (the README's test command and what CI runs).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
bash tools/build.sh
cd build
# GPU tests fail (instead of skipping) when no Vulkan device can be opened: lavapipe was
# installed above, so a skip would hide a broken GPU path.
export NLOS_REQUIRE_GPU=1
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
ctest --output-on-failure -j"$(nproc)" 2>&1 | tee ctest_output.txt
status=${PIPESTATUS[0]}
[ "$status" -eq 0 ] || exit "$status"
# No GPU test may be skipped for any reason while the measured data are present (without
# them, the tests on ../shared/data skip with a message, as every such test does).
gpu_tests=$(ctest -L gpu -N | sed -n 's/^ *Test *#[0-9]*: //p')
[ -n "$gpu_tests" ] || { echo "run_tests: no GPU tests registered" >&2; exit 1; }
skipped_gpu=$(grep -F -f <(echo "$gpu_tests") ctest_output.txt | grep -c "Skipped" || true)
if [ "$skipped_gpu" -ne 0 ] && [ -d ../../shared/data ]; then
  echo "run_tests: $skipped_gpu GPU test(s) were skipped; the GPU path is not tested" >&2
  exit 1
fi
echo "run_tests: $(echo "$gpu_tests" | wc -l) GPU tests ran on $(bin/nlos devices | head -1)"
