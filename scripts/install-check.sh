#!/usr/bin/env bash
# The installed package, as a user gets it: build the release preset, install
# it into a temporary prefix, then with only that prefix
#   - the exported targets carry none of our warning or sanitizer flags;
#   - the installed hgptrack prints its version and runs `demo --quick` from
#     the installed assets, with the source tree hidden (a private mount
#     namespace over it, when the system allows one);
#   - examples/consumer configures with find_package(HGPTrack), builds
#     without our flags, and tracks a walk with a model set that the
#     installed hgptrack trains.
# Usage: scripts/install-check.sh   (uses build/release; HGPT_JOBS=N limits the build)
# Any failure stops it with a non-zero exit.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$(pwd)
build=build/release
jobs="${HGPT_JOBS:-$(nproc)}"

./scripts/install-deps.sh
cmake --preset release >/dev/null
# The libraries and hgptrack are all that the install needs.
cmake --build "$build" -j "$jobs" --target hgptrack

work=$(mktemp -d /tmp/hgptrack-install.XXXXXX)
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null
echo "installed into $prefix"

fail() { echo "install-check: $*" >&2; exit 1; }
for f in bin/hgptrack lib/libhgpt_core.a lib/libhgpt_pipeline.a include/hgptrack/core/gp/gpdm.h \
         lib/cmake/HGPTrack/HGPTrackConfig.cmake lib/cmake/HGPTrack/HGPTrackConfigVersion.cmake \
         share/hgptrack/assets/mocap/cmu/35.asf; do
  [[ -e "$prefix/$f" ]] || fail "the install has no $f"
done
if grep -nE -- '-W[a-z]|-fsanitize|hgpt_flags' "$prefix"/lib/cmake/HGPTrack/HGPTrackTargets*.cmake; then
  fail "the exported targets carry build-only flags (above)"
fi

"$prefix/bin/hgptrack" --version
mkdir -p "$work/run"
run_demo() { (cd "$work/run" && "$prefix/bin/hgptrack" demo --quick -q); }
if unshare --mount true 2>/dev/null; then
  # An empty tmpfs over the source tree, seen by this command only.
  export -f run_demo
  export work prefix
  unshare --mount bash -c "mount -t tmpfs none '$src' && [[ ! -e '$src/assets' ]] && run_demo"
else
  echo "install-check: cannot hide the source tree (unshare --mount is not permitted);" \
       "the demo runs with it in place" >&2
  run_demo
fi
for f in demo.bvh demo.json demo.mp4; do
  [[ -s "$work/run/out/$f" ]] || fail "the installed demo wrote no out/$f"
done

# The consumer: a model set from the installed hgptrack (60-degree view
# grid, a few seconds), then the example built against the prefix alone.
assets="$prefix/share/hgptrack/assets/mocap/cmu"
"$prefix/bin/hgptrack" train --asf "$assets/35.asf" --amc "$assets/35_01.amc" --grid-step 60 \
  -o "$work/walk.hgpm" -q
cmake -S examples/consumer -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
if grep -nE -- '-W[a-z]|-fsanitize' "$work/consumer/compile_commands.json"; then
  fail "the consumer is compiled with our build-only flags (above)"
fi
cmake --build "$work/consumer"
"$work/consumer/track_walk" "$work/walk.hgpm" "$assets/35.asf" "$assets/35_02.amc" | tee "$work/poses.txt"
[[ $(grep -c '^frame ' "$work/poses.txt") -eq 10 ]] || fail "the consumer printed no 10 poses"
echo "install-check: ok"
