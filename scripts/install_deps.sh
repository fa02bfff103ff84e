#!/usr/bin/env bash
# Installs every Debian package tactex needs to build, test and plot.
# Idempotent: only missing packages are installed; a second run does nothing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev
  libode-dev
  liburdfdom-dev liburdfdom-tools liburdfdom-headers-dev libtinyxml2-dev
  libpcl-dev
  libfastrtps-dev libfastcdr-dev fastddsgen
  libcli11-dev nlohmann-json3-dev libyaml-cpp-dev libsqlite3-dev libssl-dev openssl
  libgtest-dev libgmock-dev libbenchmark-dev strace
  cyclonedds-dev cyclonedds-tools python3-rosidl python3-empy python3-lark
  libassimp-dev libspdlog-dev
  fastdds-tools iproute2 util-linux
  python3 python3-matplotlib python3-numpy python3-scipy
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${missing[*]}"
sudo_cmd=""
if [ "$(id -u)" -ne 0 ]; then sudo_cmd="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo_cmd apt-get update -qq
$sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
