#!/usr/bin/env bash
# Installs the Debian 12 packages ctamp needs, only those that are missing.
set -euo pipefail
pkgs=(build-essential cmake pkg-config libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev
      libeigen3-dev libfcl-dev libccd-dev liburdfdom-dev libassimp-dev libyaml-cpp-dev libompl-dev nlohmann-json3-dev
      clang libclang-rt-14-dev pybind11-dev python3-dev python3-numpy python3-pytest python3-jsonschema python3-matplotlib libjs-three chromium)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "ctamp: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
