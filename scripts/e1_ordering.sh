#!/usr/bin/env bash
# The E1 kernel-ordering study (docs/design.md 5): reruns
# `hgptrack eval regression` for start frames 0, 5, 10 under several
# partial-latent initialisations and settings, and prints per setting the
# mean [min-max] E1 error per kernel, the R^2 of the best linear map
# X_part -> X_all (through 0 / affine; at the initialisation), the
# exact-correspondence floor and the uninformed-lift error.
# Usage: scripts/e1_ordering.sh [data folder] [output folder]
set -euo pipefail
cd "$(dirname "$0")/.."
data="${1:-../shared/data}"
out="${2:-out/e1_ordering}"
hgptrack=./build/release/app/hgptrack
mkdir -p "$out"

run() {  # run TAG [eval regression options...]
  local tag=$1
  shift
  for s in 0 5 10; do
    "$hgptrack" eval regression --data "$data" -q --png "" --start-frame "$s" --json "$out/$tag.s$s.json" "$@" >/dev/null
  done
  python3 - "$out" "$tag" <<'PY'
import glob, json, statistics as st, sys
out, tag = sys.argv[1], sys.argv[2]
err, info = {}, {}
for f in sorted(glob.glob(f"{out}/{tag}.s*.json")):
    d = json.load(open(f))
    for r in d["rows"]:
        err.setdefault((r["motion"], r["kernel"]), []).append(r["rms_error_deg"])
    for m in d["motions"]:
        info.setdefault(m["motion"], []).append(m)
for motion, ms in info.items():
    cells = " ".join(f"{k}={st.mean(v):5.2f}[{min(v):.1f}-{max(v):.1f}]"
                     for k in ("linear", "rbf", "linear_rbf") for v in [err[(motion, k)]])
    m = ms[0]
    print(f"{tag:16s} {motion:4s} {cells}  R2 {m['linear_map_r2']:.3f}/{m['affine_map_r2']:.3f}"
          f" init {m['initial_linear_map_r2']:.3f} floor {m['floor_error_deg']:.2f}"
          f" uninformed {st.mean(x['mean_latent_error_deg'] for x in ms):.2f}")
PY
}

run pca
run pca_mean --subtract-mean
run fps60 --fps 60
run it2000 --iterations 2000
run balanced --balanced
for seed in 1 2 3; do run "rotation.$seed" --init rotation --seed "$seed"; done
for seed in 1 2 3; do run "noise0.5.$seed" --init pca_noise --init-noise 0.5 --seed "$seed"; done
for seed in 1 2 3; do run "noise1.$seed" --init pca_noise --init-noise 1.0 --seed "$seed"; done
for seed in 1 2 3; do run "random.$seed" --init random --init-noise 1.0 --seed "$seed"; done
