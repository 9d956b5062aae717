#!/usr/bin/env bash
# Sets up, builds and reconstructs the bundled real capture (assets/data_s_u.mat: the letters
# S and U at two depths) with LCT, f-k and SBL-LCT. Pictures land in out/demo/lct, out/demo/fk
# and out/demo/sbl_lct.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
bash tools/build.sh
for method in lct fk; do
  ./build/bin/nlos reconstruct assets/data_s_u.mat --method "$method" --out "out/demo/$method"
done
# SBL-LCT: every transient restored behind the bundled measured SPAD IRF, then LCT.
./build/bin/nlos reconstruct assets/data_s_u.mat --deconv sbl --out out/demo/sbl_lct
echo
echo "Pictures: out/demo/{lct,fk,sbl_lct}/{front,top,side,depth}.png"
echo "SBL's per-pixel status (converged, at the iteration cap, empty; the fit to the counts): out/demo/sbl_lct/status.png"
