#!/usr/bin/env bash
# Installs what is missing (scripts/setup.sh), configures build/ once and builds incrementally.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/setup.sh"
build=${PRISM_BUILD_DIR:-$root/build}
mkdir -p "$build"
echo "prism: building in $build (log: $build/build.log)" >&2
log="$build/build.log"
# Quiet on success; on failure the log's end says why.
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >"$log" 2>&1 || { tail -n 40 "$log" >&2; exit 1; }
fi
cmake --build "$build" -j"$(nproc)" >"$log" 2>&1 || { grep -E 'error|Error' "$log" | head -n 20 >&2; tail -n 20 "$log" >&2; exit 1; }
