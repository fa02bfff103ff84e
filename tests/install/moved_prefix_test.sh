#!/usr/bin/env bash
# An install that is moved after installing runs from its new prefix alone:
#   moved_prefix_test.sh BUILD_DIR SOURCE_DIR SOVERSION
# installs BUILD_DIR into a scratch prefix, moves the prefix, then checks
# RUNPATHs ($ORIGIN) and SONAMEs, that the wire protocol (IDL, QoS,
# PROTOCOL.md) is installed, that `tactex scenes` lists the shipped
# scenes and `tactex resources` names only the new prefix, and that a short
# stub exploration runs (plugins, goal worker, config, QoS, model found),
# under strace when there is one, with no file call into the build or source tree.
set -euo pipefail
build=$(realpath "$1")
src=$(realpath "$2")
soversion=$3
tmp=$(mktemp -d /tmp/tactex_install_test.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/a" > "$tmp/install.log"
mv "$tmp/a" "$tmp/b"
p=$tmp/b
for v in TACTEX_PREFIX TACTEX_PLUGIN_PATH TACTEX_SCENE_PATH TACTEX_MODEL_PATH TACTEX_CONFIG_PATH TACTEX_WORKER_PATH \
         TACTEX_QOS_PROFILE TACTEX_GOAL_WORKER LD_LIBRARY_PATH; do
  unset "$v"
done

# RUNPATH relative to each file, versioned SONAMEs
runpath() { readelf -d "$1" | sed -n 's/.*(RUNPATH).*\[\(.*\)\]/\1/p'; }
expect_runpath() {
  local r
  r=$(runpath "$1")
  [[ ":$r:" == *":$2:"* ]] || fail "$1: RUNPATH '$r' lacks $2"
}
libdir=$(dirname "$(find "$p" -name "libtactex_hal.so.$soversion" | head -1)")
[[ -n $libdir && $libdir == "$p"/* ]] || fail "no libtactex_hal.so.$soversion under $p"
rel=${libdir#"$p"/}
expect_runpath "$p/bin/tactex" "\$ORIGIN/../$rel"
expect_runpath "$p/bin/tactex-server" "\$ORIGIN/../$rel"
expect_runpath "$libdir/tactex/libtactex_backend_sim.so" '$ORIGIN/..'
expect_runpath "$libdir/tactex/libtactex_backend_stub.so" '$ORIGIN/..'
expect_runpath "$(find "$p" -name tactex-goal-worker)" "\$ORIGIN/../../$rel"
for lib in hal scenes exploration dds; do
  f=$libdir/libtactex_$lib.so
  [[ -L $f ]] || fail "$f: no development link"
  readelf -d "$f" | grep -q "(SONAME).*\[libtactex_$lib.so.$soversion\]" || fail "$f: SONAME is not libtactex_$lib.so.$soversion"
  expect_runpath "$f" '$ORIGIN'
done
for f in $(ldd "$p/bin/tactex" | awk '/libtactex_/ {print $3}'); do
  [[ $(realpath "$f") == "$libdir"/* ]] || fail "tactex resolved $f outside $libdir"
done
echo "runpath and soname ok (lib dir $rel)"

# the shipped scenes, from the moved prefix
scenes=$("$p/bin/tactex" scenes | awk '{print $1}' | sort)
shipped=$(ls "$src/models/scenes" | sed -n 's/\.yaml$//p' | sort)
[[ "$scenes" == "$shipped" ]] || fail "tactex scenes listed:\n$scenes\nshipped:\n$shipped"
[[ -f $p/share/tactex/scripts/make_security.sh && -f $p/share/doc/tactex/ARCHITECTURE.md ]] || fail "scripts or docs not installed"
# the wire protocol: the IDL and QoS a third-party client builds from, and their description
cmp -s "$p/share/tactex/idl/tactex_msgs.idl" "$src/idl/tactex_msgs.idl" || fail "share/tactex/idl/tactex_msgs.idl not installed"
cmp -s "$p/share/tactex/config/tactex_qos.xml" "$src/config/tactex_qos.xml" || fail "share/tactex/config/tactex_qos.xml not installed"
# the ROS 2 face's wire IDL, its ROS 2 IDL and tactex_msgs as a ROS 2 package
grep -q "struct PointCloud2_" "$p/share/tactex/idl/tactex_ros2_dds.idl" || fail "share/tactex/idl/tactex_ros2_dds.idl not installed"
[[ -f $p/share/tactex/idl/ros2/tactex_msgs/action/Explore.idl && -f $p/share/tactex/idl/ros2/sensor_msgs/msg/PointCloud2.idl ]] \
  || fail "the ROS 2 IDL is not installed under share/tactex/idl/ros2"
cmp -s "$p/share/tactex/ros2/tactex_msgs/action/Explore.action" "$src/idl/ros2/tactex_msgs/action/Explore.action" \
  || fail "share/tactex/ros2/tactex_msgs not installed"
[[ -f $p/share/doc/tactex/PROTOCOL.md ]] || fail "share/doc/tactex/PROTOCOL.md not installed"
"$p/bin/tactex" resources > "$tmp/resources.txt"
cat "$tmp/resources.txt"
[[ $(wc -l < "$tmp/resources.txt") -ge 5 ]] || fail "tactex resources printed too little"
while read -r kind dir; do
  [[ $dir == "$p"/* ]] || fail "$kind directory $dir is not under the moved prefix $p"
done < "$tmp/resources.txt"

# one short exploration: plugins, worker, config, QoS, preset and model from the prefix
run=("$p/bin/tactex" explore --local --backend stub --backend-options '{time_scale: 0}' --scene sphere_r50_close
     --preset paper --steps 50 --quiet --out "$tmp/out")
cd "$tmp"
if command -v strace > /dev/null; then
  strace -f -qq -o "$tmp/trace" -e trace=%file "${run[@]}"
  if grep -E "\"($build|$src)(/|\")" "$tmp/trace" > "$tmp/tree_access"; then
    head -20 "$tmp/tree_access" >&2
    fail "the installed tactex touched the build or source tree"
  fi
  for used in "$libdir/tactex/libtactex_backend_stub.so" tactex-goal-worker share/tactex/config/tactex_qos.xml \
              share/tactex/config/presets/paper.yaml share/tactex/models/tactex_hand.urdf share/tactex/models/scenes/sphere_r50_close.yaml; do
    grep -q "\"$p/.*${used#"$p"/}\"" "$tmp/trace" || fail "strace shows no use of $used under $p"
  done
  echo "strace: plugin, worker, QoS, preset, model and scene from $p; no file call in $build or $src"
else
  "${run[@]}"
fi
[[ -s $tmp/out/report.json ]] || fail "no report.json in $tmp/out"
echo "moved install ok"
