#!/usr/bin/env bash
# Installs the Debian packages laserseq needs (the same list as cmake/laserseqDependencies.cmake),
# only those that are missing. Installing needs root; with everything present it needs nothing.
# --tests adds what only the tests need: Chromium, for the plan report's browser test; Mono's C# compiler
# and runtime, for the C# client of the C API (tests/csharp); pytest, for the Python module's tests.
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libeigen3-dev libnlopt-dev libnlopt-cxx-dev libfcl-dev libccd-dev
  libgtest-dev libbenchmark-dev nlohmann-json3-dev libcli11-dev liburdfdom-dev
  libjs-three
)
# The Python module (python/): pybind11, libpython's headers, numpy.
packages+=(pybind11-dev python3-dev python3-numpy)
if [ "${1:-}" = "--tests" ]; then
  packages+=(chromium)
  packages+=(mono-mcs mono-runtime)
  packages+=(python3-pytest)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "laserseq: installing missing Debian packages: ${missing[*]}" >&2
if [ "$(id -u)" -ne 0 ]; then
  echo "laserseq: run this command as root (or with sudo) to install them" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
