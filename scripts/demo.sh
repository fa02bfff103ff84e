#!/usr/bin/env bash
# Sets everything up, builds, and runs the main job: the paper's sphere
# (r = 5 cm, close placement, 2500 steps) explored in the ODE simulation
# through the DDS exploration service, outputs and figures in out/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/build.sh"
out="${TACTEX_OUT:-$root/out/sphere_r50_close}"
"$root/build/apps/tactex" explore --local --backend sim --scene sphere_r50_close --force --out "$out"
/usr/bin/python3 "$root/scripts/tactex_plot.py" "$out"
