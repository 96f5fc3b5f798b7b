#!/usr/bin/env bash
# The whole test suite: install, build (Release), run every CTest test.
# Usage: scripts/test.sh [release|sanitize] [extra ctest args]
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
shift || true
# The packages the build needs, and those that only tests read.
./scripts/install-deps.sh --test-data
./scripts/build.sh "$preset"
ctest --preset "$preset" "$@"
