#!/usr/bin/env bash
# Sets up, builds and runs every test (the README's test command and what CI runs).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
bash tools/build.sh
cd build
ctest --output-on-failure -j"$(nproc)"
