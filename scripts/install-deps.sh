#!/usr/bin/env bash
# Installs brdfkit's build and test dependencies from Debian 12's archive. Idempotent: when
# every package is already installed it does nothing (and needs no network).
set -euo pipefail
# openimageio-tools: Debian 12's OpenImageIOConfig.cmake names its tools (/usr/bin/iconvert...)
# as imported targets, and find_package fails where they are absent (--no-install-recommends).
# strace: a CLI test shows that an OBJ's mtllib line opens no file.
# clang-format-14: scripts/check-format.sh. clang, libfuzzer-14-dev: the fuzz targets (fuzz/).
# libssl-dev: SHA-256 of fitted data from libcrypto. libhwy-dev: the batch evaluator's SIMD
# (Google Highway). libhdf5-dev: Neural-BRDF networks. ccache: CMakeLists.txt compiles through
# it, so that a second build (a fresh clone included) compiles only what changed.
packages=(
  cmake g++ make pkgconf
  libglm-dev nlohmann-json3-dev libcli11-dev
  libceres-dev libeigen3-dev
  libopenexr-dev libpng-dev libopenimageio-dev openimageio-tools
  libgtest-dev libgmock-dev librapidcheck-dev libbenchmark-dev
  gnuplot-nox glslang-tools
  libegl-dev libopengl-dev libgl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri
  libtinyobjloader-dev spirv-tools libosmesa6
  strace
  clang-format-14 clang libfuzzer-14-dev libssl-dev
  libhwy-dev libhdf5-dev
  ccache
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi
sudo=()
if [ "$(id -u)" -ne 0 ]; then sudo=(sudo); fi
echo "install-deps: installing ${missing[*]}"
"${sudo[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
