#!/usr/bin/env bash
# The whole test suite, from a fresh clone: install, build, run CTest (unit, gpu and cli labels)
# on lavapipe with validation and synchronization validation. Extra arguments go to ctest,
# e.g. scripts/test.sh -L unit
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/build.sh"
cd "${PRISM_BUILD_DIR:-$root/build}"
exec ctest --output-on-failure -j"$(nproc)" "$@"
