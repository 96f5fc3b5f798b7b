#!/usr/bin/env bash
# The automatic view start on renders (docs/design.md 4.1): renders a CMU trial
# (35_01 unless TRIAL says otherwise) at 8 azimuths x 2 elevations (kept in OUT
# and reused), tracks each rendering's true points with no --view, and prints
# the view error against the truth.
#
# usage: scripts/auto_view_eval.sh [OUT] [extra track options...]
#   OUT defaults to out/auto_view; MODEL (env) defaults to models/demo.hgpm,
#   HGPTRACK (env) to build/release/app/hgptrack, INPUT (env) "points" (the
#   rendered truth points) or "video" (the silhouette detector on the MP4),
#   TRIAL (env) the AMC file to render (default assets/mocap/cmu/35_01.amc;
#   its ASF, ASF (env), defaults to assets/mocap/cmu/35.asf).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/auto_view}
shift || true
MODEL=${MODEL:-models/demo.hgpm}
HGPTRACK=${HGPTRACK:-build/release/app/hgptrack}
INPUT=${INPUT:-points}
TRIAL=${TRIAL:-assets/mocap/cmu/35_01.amc}
ASF=${ASF:-assets/mocap/cmu/35.asf}
mkdir -p "$OUT"
for phi in 10 30; do
  for theta in 0 45 90 135 180 225 270 315; do
    r="$OUT/r_${theta}_${phi}"
    if [ ! -f "$r.json" ]; then
      "$HGPTRACK" render-mocap --asf "$ASF" --amc "$TRIAL" \
        --view "$theta,$phi" --anchor middle -o "$r.mp4" --truth "$r.json" -q >/dev/null
    fi
    t="$OUT/t_${theta}_${phi}"
    if [ "$INPUT" = video ]; then
      "$HGPTRACK" track "$r.mp4" --model "$MODEL" -o "$t" --no-overlay -q "$@" >/dev/null
    else
      "$HGPTRACK" track --points "$r.json" --model "$MODEL" -o "$t" -q "$@" >/dev/null
    fi
    printf "theta %3d phi %2d: %s\n" "$theta" "$phi" "$(python3 scripts/view_error.py "$t.json" "$r.json")"
  done
done
