#!/usr/bin/env bash
# Installs missing Debian packages, then configures and builds tactex in
# ./build (Ninja, Release). Incremental: a second run rebuilds only changes.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install_deps.sh"
jobs="${TACTEX_JOBS:-$(nproc)}"
if [ ! -f "$root/build/build.ninja" ]; then
  cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
ninja -C "$root/build" -j "$jobs"
