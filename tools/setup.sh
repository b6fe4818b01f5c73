#!/usr/bin/env bash
# Installs the Debian packages polyshear needs (only those missing) and builds it.
# Idempotent, and quiet when everything is present. Usage: tools/setup.sh [TARGET...]
# builds the named targets (command 1 needs only the program, polyshear), every target
# (the tests and benchmarks too) when none is named.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  g++ cmake ninja-build git pkg-config
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libhdf5-dev hdf5-tools zlib1g-dev
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libspdlog-dev libtbb-dev
  libgtest-dev libgmock-dev libbenchmark-dev librapidcheck-dev
  snakemake python3-pandas python3-matplotlib python3-h5py python3-scipy
  python3-pytest python3-jsonschema python3-yaml python3-vtk9 python3-jinja2
  chromium chromium-driver python3-selenium
)

missing=()
for package in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$package" 2>/dev/null || true)
  [[ $status == "install ok installed" ]] || missing+=("$package")
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [[ $(id -u) -eq 0 ]] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

jobs=$(nproc)
if [[ ! -f build/build.ninja ]]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build build -j "$jobs" ${1:+--target "$@"} | grep -vE '^\[[0-9]+/[0-9]+\]' || true
test -x build/polyshear || { echo "setup: build failed" >&2; exit 1; }
