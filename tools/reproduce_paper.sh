#!/usr/bin/env bash
# Sets up, builds and reproduces our analogues of the paper's Tables 2 and 3 and Figure 5
# (simulated letters E and F, broad IRF). Results: out/paper/{tables.md,figure5.png,results.json}.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
bash tools/build.sh
./build/bin/nlos_reproduce_paper --out out/paper "$@"
