#!/usr/bin/env bash
# Installs the Debian 12 packages raymcl needs when any is missing.
# Idempotent: does nothing when everything is present.
set -euo pipefail
PKGS=(
  build-essential cmake ninja-build ccache pkg-config git
  libembree-dev libtbb-dev libeigen3-dev
  libopencv-dev libopencv-contrib-dev libopenni2-dev
  liblcm-dev liblcm-bin
  libboost-program-options-dev
  libboost-dev               # Boost.Beast and Asio (raymcl-web)
  libgtest-dev libgmock-dev libbenchmark-dev
  libassimp-dev libyaml-cpp-dev zlib1g-dev
  libopen3d-dev              # raymcl-map fuse/simplify: TSDF fusion, marching cubes, decimation
  python3 python3-venv iproute2
  clang libclang-rt-14-dev   # make fuzz: libFuzzer (-fsanitize=fuzzer) with ASan/UBSan
  clang-format               # make format (.clang-format)
  chromium                   # headless browser for raymcl-web's tests (tests/tools/test_web_browser)
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
