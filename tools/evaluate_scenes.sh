#!/usr/bin/env bash
# Sets up, builds and scores SBL-LCT against LCT, RL-LCT and TK-LCT on the scenes of
# assets/scenes/evaluation_scenes.txt (or --scenes FILE). Results: out/scenes/{scenes.md,scenes.json,scenes.png}.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
bash tools/build.sh
./build/bin/nlos_evaluate_scenes --out out/scenes "$@"
