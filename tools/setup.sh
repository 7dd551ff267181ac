#!/usr/bin/env bash
# Installs every build and test dependency of aerofit from Debian packages.
# Idempotent: packages already present are left alone.
set -euo pipefail
pkgs=(
  build-essential cmake pkg-config
  # Ninja: tools/run_tests.sh builds with it when it is there (both cores
  # busy to the end of each build, where Make idles one).
  ninja-build
  # Compiler cache: the second build of the libraries (the ctest
  # PackageConsumerWithoutVision) reuses the first's objects.
  ccache
  libeigen3-dev libceres-dev libopencv-dev nlohmann-json3-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev
  libplplot-dev plplot-driver-cairo
  # The hardening builds (tools/run_tests.sh in CI, tools/fuzz.sh): clang with
  # its sanitizer and libFuzzer runtimes, and llvm-symbolizer for the reports.
  clang libclang-rt-14-dev llvm-14
  # The format check (tools/check_format.sh, in CI).
  clang-format
  # The Python module (python/): pybind11 and the interpreter's headers;
  # numpy for its arrays, pytest for its tests, matplotlib for its examples.
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
