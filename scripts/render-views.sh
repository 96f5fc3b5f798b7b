#!/usr/bin/env bash
# Renders one trial at 8 azimuths x 2 elevations, small and short, for the
# view tests (an automatic start must tell them apart): for each view an MP4
# with an empty opening, its truth JSON and marks (docs/formats.md: Marks
# JSON, with the true view range).
# Usage: scripts/render-views.sh [OUT_DIR] [extra render-mocap options]
#   OUT_DIR defaults to out/views; files are OUT_DIR/view_T<theta>_P<phi>.{mp4,truth.json,marks.json}.
# Environment: HGPTRACK (default build/release/app/hgptrack), DATA (a folder
# with mocap/cmu/35.asf and 35_02.amc; default assets), FRAMES (default 45),
# SIZE (default 320x240), EMPTY (empty frames first, default 30).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/views}"
shift || true
hgptrack="${HGPTRACK:-build/release/app/hgptrack}"
data="${DATA:-assets}"
frames="${FRAMES:-45}"
size="${SIZE:-320x240}"
empty="${EMPTY:-30}"
if [[ ! -x "$hgptrack" ]]; then
  echo "render-views.sh: $hgptrack not found; build it first (scripts/build.sh)" >&2
  exit 1
fi
mkdir -p "$out"
for phi in 0 30; do
  for theta in 0 45 90 135 180 225 270 315; do
    name="$out/view_T${theta}_P${phi}"
    "$hgptrack" render-mocap --asf "$data/mocap/cmu/35.asf" --amc "$data/mocap/cmu/35_02.amc" \
      --view "$theta,$phi" --size "$size" --count "$frames" --empty-frames "$empty" --anchor middle --msaa 2 -q \
      -o "$name.mp4" --truth "$name.truth.json" --marks-out "$name.marks.json" --marks-every 5 "$@" >/dev/null
    echo "$name.mp4 (theta $theta, phi $phi)"
  done
done
