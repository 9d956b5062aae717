#!/usr/bin/env bash
# Sets up, builds and reconstructs the bundled real capture (assets/data_s_u.mat: the letters
# S and U at two depths) with LCT and f-k. Pictures land in out/demo/lct and out/demo/fk.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
bash tools/build.sh
for method in lct fk; do
  ./build/bin/nlos reconstruct assets/data_s_u.mat --method "$method" --out "out/demo/$method"
done
echo
echo "Pictures: out/demo/lct/{front,top,side,depth}.png and out/demo/fk/{front,top,side,depth}.png"
