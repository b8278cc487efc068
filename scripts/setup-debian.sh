#!/usr/bin/env bash
# Installs everything lpvbox needs to build, test, fuzz and plot, on Debian 12 (bookworm).
# Run as root (or with sudo available). The same list is used by CI (.ci/run).
set -euo pipefail

packages=(
  cmake ninja-build g++ clang libclang-rt-14-dev   # toolchain (clang + libFuzzer for fuzz/)
  libeigen3-dev libcli11-dev nlohmann-json3-dev     # library and command line
  libgtest-dev libgmock-dev librapidcheck-dev       # tests
  libbenchmark-dev                                  # bench/
  libsdp-dev                                        # semidefinite programming (LMIs of Theorem 1)
  pybind11-dev python3-numpy python3-pytest python3-matplotlib   # Python bindings and scripts
  python3-distributed                               # python3 -m lpvbox.campaign --scheduler (Dask)
  python3-dev python3-venv                          # python/: headers; the venv of .ci/run
  python3-skbuild python3-build python3-setuptools python3-wheel python3-pip   # the wheel (setup.py)
  unzip                                             # scripts/check-wheel.sh lists the wheel
  ccache                                            # .ci/run: the wheel reuses the release build's objects
  librsvg2-bin                                      # rsvg-convert: SVG plots to PNG
  libpng-dev                                        # scene.png of lpvbox highway
  chromium                                          # headless test of viewer.html (tests/highway)
  ca-certificates
)

if [[ $(id -u) -eq 0 ]]; then
  sudo=()
elif command -v sudo >/dev/null; then
  sudo=(sudo)
else
  echo "setup-debian.sh: run as root (or install sudo)" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update
"${sudo[@]}" apt-get install -y --no-install-recommends "${packages[@]}"
