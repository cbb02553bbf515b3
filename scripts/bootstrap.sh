#!/usr/bin/env bash
# Installs every Debian package that building, testing, benchmarking and plotting vssga need.
# Non-interactive and idempotent: when everything is present it only runs dpkg-query and exits.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libtbb-dev libfmt-dev libspdlog-dev
  libcli11-dev nlohmann-json3-dev libtomlplusplus-dev
  doctest-dev libbenchmark-dev
  liborocos-kdl-dev   # optional: KDL comparison benchmarks
  gnuplot-nox         # plots (PNG and SVG)
  libopenmpi-dev openmpi-bin   # MPI sweeps (mpirun -np N vssga sweep ...)
  clang libclang-rt-14-dev     # libFuzzer targets (preset fuzz, scripts/fuzz.sh)
  clang-format-14              # the pinned formatter (scripts/check_format.sh, CI)
  pybind11-dev python3-dev python3-numpy python3-pytest   # the Python module (app/python), its tests
  python3-scipy python3-matplotlib   # docs/examples/ (scipy differential evolution, tracking plot)
  # optional: the pagmo baselines (ga.algorithm = "de", ...; docs/BASELINES.md). pagmo's CMake
  # config needs Boost.Serialization and Eigen (already above); without it VSSGA_PAGMO is OFF.
  libpagmo-dev libboost-serialization-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "bootstrap: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
