#!/usr/bin/env bash
# Install the Debian packages modyn needs to build, test and benchmark, and the
# web viewer's npm packages (viewer/package-lock.json: three.js, esbuild).
# Idempotent: checks each package with dpkg-query and installs only the missing
# ones (apt-get update runs only when something is missing), and runs npm ci
# only when viewer/node_modules is missing or older than the lock file. Needs
# root (or sudo).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

PACKAGES=(
  build-essential cmake ninja-build pkg-config ccache
  libeigen3-dev libtinyxml2-dev liburdfdom-dev libyaml-cpp-dev
  libcli11-dev nlohmann-json3-dev
  libcairo2-dev fonts-dejavu-core libassimp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  liborocos-kdl-dev libmujoco-dev
  clang libclang-rt-14-dev clang-format clang-tidy
  python3 python3-dev python3-numpy pybind11-dev
  nodejs chromium
)

missing=()
for p in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  if [[ "$status" != "installed" ]]; then
    missing+=("$p")
  fi
done

# npm: Debian's package, unless the nodejs installed carries its own (NodeSource's
# does, and conflicts with Debian's npm).
if ! command -v npm > /dev/null; then
  missing+=(npm)
fi

SUDO=()
if [[ $(id -u) -ne 0 ]]; then
  SUDO=(sudo)
fi
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
else
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${SUDO[@]}" apt-get update -q
  "${SUDO[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# The web viewer's page is bundled at build time from these (CMakeLists.txt).
VIEWER="$ROOT/viewer"
if [[ ! -f "$VIEWER/node_modules/.package-lock.json" ||
      "$VIEWER/package-lock.json" -nt "$VIEWER/node_modules/.package-lock.json" ]]; then
  echo "setup: npm ci in viewer/ (three.js, esbuild)"
  (cd "$VIEWER" && npm ci --no-audit --no-fund)
else
  echo "setup: viewer/node_modules up to date"
fi
