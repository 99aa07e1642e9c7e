#!/usr/bin/env bash
# Installs every Debian 12 package ToF Workbench needs to build, test and run.
# Safe to run again: packages already present are skipped.
#   scripts/install-deps.sh        what the build, the tests and CI need
#   scripts/install-deps.sh fuzz   also clang and libFuzzer, for the fuzz preset (scripts/fuzz.sh)
#   scripts/install-deps.sh dev    also the developer tools: stress-ng (scripts/check-determinism.sh),
#                                  xdotool and ImageMagick (driving the workbench under Xvfb, as a user)
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config
  qt6-base-dev qt6-base-dev-tools qt6-tools-dev qt6-tools-dev-tools qt6-l10n-tools
  libqt6opengl6-dev qt6-charts-dev qt6-svg-dev
  libvtk9-dev libpcl-dev libopencv-dev libeigen3-dev libpng-dev libtiff-dev libjpeg62-turbo-dev libavformat-dev libavcodec-dev libavutil-dev
  libopenexr-dev zlib1g-dev
  nlohmann-json3-dev libcli11-dev libtbb-dev libxxhash-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin  # MPI: VTK's exported targets name it; tofcli --mpi (tof_mpi, docs/scale-out.md) and its tests run mpirun
  xvfb xauth libgl1-mesa-dri mesa-utils fonts-dejavu-core
  python3-sklearn
  pybind11-dev python3-dev python3-numpy python3-pytest  # the Python module tofworkbench and its tests (python/)
  help2man librsvg2-bin appstream desktop-file-utils dpkg-dev file  # man pages, PNG icons, metadata checks, the .deb
  qt6-translations-l10n  # Qt's own German (standard buttons, file dialogs), loaded beside tofworkbench_de.qm
)
if [ "${1:-}" = fuzz ]; then
  PACKAGES+=(clang-14 libclang-rt-14-dev)  # libFuzzer, ASan and UBSan runtimes (the fuzz preset)
fi
if [ "${1:-}" = dev ]; then
  PACKAGES+=(stress-ng)  # CPU load for scripts/check-determinism.sh --load
  PACKAGES+=(xdotool imagemagick)  # clicks, keys and strokes under Xvfb; `import -window root` screenshots
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
