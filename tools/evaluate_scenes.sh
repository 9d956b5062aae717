#!/usr/bin/env bash
# Sets up, builds and scores SBL-LCT against LCT, RL-LCT and TK-LCT on the scenes of
# assets/scenes/evaluation_scenes.txt (or --scenes FILE). Results: out/scenes/{scenes.md,scenes.json,scenes.png}.
#
# With --all first: every scene set of the README's status table (each file of assets/scenes/
# but tilted_surfaces.txt and measured_irf_draws.txt, which gather scenes of the others, and
# letter_beside_filled_area.txt, one seen scene taken apart) into out/scenes/NAME/, then their
# summary (nlos_summarise_scenes) into out/scenes/summary.md. The flags after it go to every
# run: --seed-offset 1 for the second Poisson draws, --first N for a quick pass.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
bash tools/build.sh
if [ "${1:-}" != "--all" ]; then
  ./build/bin/nlos_evaluate_scenes --out out/scenes "$@"
  exit 0
fi
shift
runs=()
for file in assets/scenes/*.txt; do
  name=$(basename "$file" .txt)
  [ "$name" = tilted_surfaces ] && continue        # gathers scenes of the other sets
  [ "$name" = measured_irf_draws ] && continue     # likewise
  [ "$name" = letter_beside_filled_area ] && continue  # one seen scene taken apart
  echo "== $file"
  ./build/bin/nlos_evaluate_scenes --scenes "$file" --out "out/scenes/$name" "$@"
  runs+=("out/scenes/$name")
done
# Written beside, then moved: a summary that failed leaves no half-written file.
if ! ./build/bin/nlos_summarise_scenes "${runs[@]}" > out/scenes/summary.md.part; then
  rm -f out/scenes/summary.md.part
  exit 2
fi
mv out/scenes/summary.md.part out/scenes/summary.md
cat out/scenes/summary.md
