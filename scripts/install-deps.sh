#!/usr/bin/env bash
# install-deps.sh — installs every FacePlay build/test dependency from Debian 12 packages.
# Idempotent; needs root (or sudo). The CUDA toolkit is optional and is taken from the machine
# (/usr/local/cuda) when present; without it the build is CPU-only.
set -euo pipefail
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
PKGS=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libnlopt-cxx-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
  libcli11-dev libxxhash-dev libtinyobjloader-dev libmetis-dev libmeshoptimizer-dev libdraco-dev
  libopenblas-dev
  catch2
  libglfw3-dev libglm-dev libimgui-dev libepoxy-dev
  libegl-dev libgl-dev libegl1-mesa-dev libgl1-mesa-dri libegl-mesa0 libgles-dev
  xvfb xauth xz-utils
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all ${#PKGS[@]} packages present"
fi

# The Khronos glTF-Validator (npm package gltf-validator) for the tests that validate every file FacePlay writes
# (tests/cli/gltf_validator_test.cpp; skipped with a message when node or the package is absent).
if command -v npm >/dev/null 2>&1; then
  if npm ls -g gltf-validator >/dev/null 2>&1; then
    echo "install-deps: gltf-validator present"
  else
    echo "install-deps: installing gltf-validator (npm, global)"
    $SUDO npm install -g --no-audit --no-fund gltf-validator@2.0.0-dev.3.10 ||
      echo "install-deps: could not install gltf-validator (no network?): the glTF-Validator tests will be skipped"
  fi
else
  echo "install-deps: npm not found: the glTF-Validator tests will be skipped"
fi
