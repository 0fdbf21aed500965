#!/usr/bin/env bash
# Regenerates the figures in docs/ from the bundled scenes, with the commands the docs name:
#   box_front_overview.png, box_front_stereo.png   posegrasp run scenes/box_front.toml (its figures)
#   box_front.png, cylinder_front.png              tools/plot_run.py on the run reports
#   workbench.png                                  posegrasp gui scenes/box_front.toml --screenshot
#   results_box_*.png                              posegrasp experiment scenes/box_front.toml
#
#   tools/regenerate_figures.sh [OUT_DIR [TRIALS [FORMAT]]]
#
# OUT_DIR defaults to docs/, TRIALS to 100 (as docs/results.md measured them; ≈ 2 minutes with two
# cores), FORMAT (png, svg or pdf) to png for the experiment plots. tools/plot_run.py needs
# matplotlib and numpy; without them those two figures are skipped, and the script says so.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs}
trials=${2:-100}
format=${3:-png}
mkdir -p "$out"
cargo build --release --quiet
bin=target/release/posegrasp
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$bin" run scenes/box_front.toml --out "$tmp/box_front"
cp "$tmp/box_front/overview.png" "$out/box_front_overview.png"
cp "$tmp/box_front/stereo.png" "$out/box_front_stereo.png"
"$bin" run scenes/cylinder_front.toml --out "$tmp/cylinder_front" --no-figures
if python3 -c "import matplotlib, numpy" 2>/dev/null; then
  python3 tools/plot_run.py "$tmp/box_front/report.json" "$out/box_front.png"
  python3 tools/plot_run.py "$tmp/cylinder_front/report.json" "$out/cylinder_front.png"
else
  echo "box_front.png and cylinder_front.png not made: tools/plot_run.py needs matplotlib and numpy (pip install matplotlib numpy)" >&2
fi
"$bin" gui scenes/box_front.toml --screenshot "$out/workbench.png"
"$bin" experiment scenes/box_front.toml --trials "$trials" --jobs 2 --format "$format" --out "$tmp/exp_box"
for plot in success calibration icp_points clearance; do
  cp "$tmp/exp_box/$plot.$format" "$out/results_box_$plot.$format"
done
echo "wrote the figures into $out" >&2
