#!/usr/bin/env bash
# The detector's pelvis against truth (docs/detector.md: Pelvis from the
# shape): 35_02 rendered at 8 azimuths x 2 elevations (scripts/render-views.sh)
# and scored with `hgptrack eval video`, whose pelvis error is a fraction of
# the body height; the azimuths 0, 90, 180, 270 are the tuning views and 45,
# 135, 225, 315 the held-out ones, summarised apart. Optionally the real clip
# with its hand marks too.
# Usage: scripts/pelvis-bias.sh OUT_DIR MODEL.hgpm [extra eval video options, e.g. --settings S.json]
# Environment: HGPTRACK (default build/release/app/hgptrack), SIZE (640x480),
# FRAMES (90), RENDER=0 to reuse OUT_DIR/views, REAL=1 to score the real clip
# (../shared/data/video/intel_one_by_one_person_detection.mp4 with
# assets/marks/intel_one_by_one_person_detection.marks.json) as well.
# Marks put the pelvis between the hip joints (the renders' marks too); the
# detector aims at the skeleton's root, and `eval video` moves its pelvis down
# by the model skeleton's rest drop before scoring it (docs/formats.md: Video
# evaluation JSON), so both are scored at the marks' point.
# Prints one line per view and the summaries; writes OUT_DIR/*.eval.json.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ $# -lt 2 ]]; then
  echo "usage: scripts/pelvis-bias.sh OUT_DIR MODEL.hgpm [eval video options]" >&2
  exit 2
fi
out="$1"
model="$2"
shift 2
hgptrack="${HGPTRACK:-build/release/app/hgptrack}"
mkdir -p "$out"
if [[ "${RENDER:-1}" != 0 ]]; then
  HGPTRACK="$hgptrack" SIZE="${SIZE:-640x480}" FRAMES="${FRAMES:-90}" scripts/render-views.sh "$out/views" >/dev/null
fi
for phi in 0 30; do
  for theta in 0 45 90 135 180 225 270 315; do
    name="view_T${theta}_P${phi}"
    "$hgptrack" eval video "$out/views/$name.mp4" --marks "$out/views/$name.marks.json" --model "$model" \
      --view "$theta" "$phi" -q -o "$out/$name.eval.json" "$@" >/dev/null
  done
done
if [[ "${REAL:-0}" != 0 ]]; then
  "$hgptrack" eval video ../shared/data/video/intel_one_by_one_person_detection.mp4 \
    --marks assets/marks/intel_one_by_one_person_detection.marks.json --model "$model" -q \
    -o "$out/real.eval.json" "$@" >/dev/null
fi
python3 - "$out" <<'EOF'
import glob, json, os, sys
out = sys.argv[1]
groups = {"tuning (0, 90, 180, 270)": [], "held out (45, 135, 225, 315)": []}
def detector(path):
    doc = json.load(open(path))
    return next(s for s in doc["stages"] if s["name"] == "detector")
print("view          pelvis/h  pelvis px  pck(all)  pck(pelvis)")
for path in sorted(glob.glob(os.path.join(out, "view_*.eval.json"))):
    d = detector(path)
    name = os.path.basename(path)[: -len(".eval.json")]
    theta = int(name.split("_")[1][1:])
    p = d["pelvis"]
    print(f"{name:13s} {p['mean_error_height']:.4f}    {p['mean_error_px']:6.1f}    {d['all']['pck']:.3f}     {p['pck']:.3f}")
    groups["tuning (0, 90, 180, 270)" if theta % 90 == 0 else "held out (45, 135, 225, 315)"].append(d)
for g, ds in groups.items():
    if not ds:
        continue
    n = sum(d["pelvis"]["reported"] for d in ds)
    pel = sum(d["pelvis"]["mean_error_height"] * d["pelvis"]["reported"] for d in ds) / n
    marked = sum(d["all"]["marked"] for d in ds)
    pck = sum(d["all"]["correct"] for d in ds) / marked
    worst = max(d["pelvis"]["mean_error_height"] for d in ds)
    print(f"{g}: pelvis {pel:.4f} of the height (worst view {worst:.4f}), PCK@0.1h of all points {pck:.3f}")
for name, what in (("real", "its marks"),):
    path = os.path.join(out, name + ".eval.json")
    if not os.path.exists(path):
        continue
    d = detector(path)
    errs = sorted(p["error_px"] / f["height_px"] for f in d["frames"] for p in f["points"]
                  if p["point"] == "pelvis" and p["error_px"] is not None)
    print(f"real clip against {what}: pelvis {d['pelvis']['mean_error_height']:.4f} of the height "
          f"({d['pelvis']['mean_error_px']:.1f} px; median {errs[len(errs) // 2]:.4f}), "
          f"PCK@0.1h of all points {d['all']['pck']:.3f} ({d['all']['correct']}/{d['all']['marked']})")
EOF
