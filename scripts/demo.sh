#!/usr/bin/env bash
# The main job: install, build hgptrack (Release) and run `hgptrack demo`.
# The demo reads the CMU files shipped in assets/ unless --data says
# otherwise; every argument goes to the demo (--quick, --data DIR, --view T P, ...).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target hgptrack
exec ./build/release/app/hgptrack demo "$@"
