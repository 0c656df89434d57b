#!/usr/bin/env bash
# Install the Debian packages modyn needs to build, test and benchmark.
# Idempotent: checks each package with dpkg-query and installs only the missing
# ones (apt-get update runs only when something is missing). Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config ccache
  libeigen3-dev libtinyxml2-dev liburdfdom-dev libyaml-cpp-dev
  libcli11-dev nlohmann-json3-dev
  libcairo2-dev fonts-dejavu-core
  libgtest-dev libgmock-dev libbenchmark-dev
  liborocos-kdl-dev libmujoco-dev
  clang libclang-rt-14-dev clang-format clang-tidy
  python3 python3-dev python3-numpy pybind11-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  if [[ "$status" != "installed" ]]; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=()
if [[ $(id -u) -ne 0 ]]; then
  SUDO=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -q
"${SUDO[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
