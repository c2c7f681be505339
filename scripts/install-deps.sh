#!/usr/bin/env bash
# Installs every package lightplan builds, tests and runs with, from Debian 12's archive.
# Idempotent: does nothing (and needs no network) when everything is already installed.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git ccache
  # the sanitizer tree (scripts/build.sh asan): its tests and the libFuzzer targets
  clang libclang-rt-14-dev
  # the format check (scripts/check-format.sh, CTest layers.clang_format)
  clang-format
  libeigen3-dev libtbb-dev libopenimageio-dev openimageio-tools libtinygltf-dev libassimp-dev libceres-dev
  # the studio's HTTP server (app/studio)
  libcpp-httplib-dev
  nlohmann-json3-dev libhdf5-dev hdf5-tools libbenchmark-dev libgtest-dev libfftw3-dev ffmpeg
  # the man pages, made from each command's --help at build time (cmake/man_pages.cmake)
  help2man
  python3-h5py python3-matplotlib python3-numpy python3-pytest
  # analysis/motion_decomposition.py (regions of the guide by morphology)
  python3-scipy
  # the `lightplan` Python module (python/, docs/python.md): pybind11 and the interpreter's headers
  pybind11-dev python3-dev
  # tests/export_blender_test.cpp imports exported scenes; its glTF add-on needs python3-numpy (above)
  blender
  # the studio's browser test (tests/studio/): headless Chromium driven by Selenium
  chromium chromium-driver python3-selenium
  # notebooks (scripts/notebooks.sh) and the Slurm job-array test (tests/python/test_slurm.py)
  jupyter-nbconvert python3-nbconvert python3-nbformat python3-ipykernel jupyter-notebook
  slurm-wlm munge
  # the studio page's lint (tests/lint_studio_js.sh: ESLint from the npm registry, pinned)
  nodejs
)
# Debian's npm, unless npm is there already: NodeSource's nodejs package carries its own npm and
# conflicts with Debian's (installing it would replace that nodejs).
command -v npm > /dev/null || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# A fresh machine installs ~660 packages (~555 MB of downloads, ~2.4 GB unpacked); without an fsync
# per file dpkg is much faster, and an interrupted install is simply run again.
$SUDO apt-get install -y -qq --no-install-recommends -o Dpkg::Options::=--force-unsafe-io "${missing[@]}"
