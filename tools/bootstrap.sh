#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine for Sandglass, builds it (Release) and runs one job:
#   tools/bootstrap.sh demo   install what is missing, build, run the default hopper demo
#   tools/bootstrap.sh test   install what is missing, build, check the formatting, run the whole test suite
#   tools/bootstrap.sh build  install what is missing and build
# Packages are installed with apt-get, as root or through sudo. The build goes to build/release.
set -euo pipefail

job=${1:-}
case "$job" in demo|test|build) ;; *) echo "usage: $0 demo|test|build" >&2; exit 64 ;; esac

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build/release"

# ---- Debian packages ------------------------------------------------------------------------------
packages=(cmake ninja-build g++ pkg-config
          libtomlplusplus-dev libcli11-dev libglm-dev libeigen3-dev nlohmann-json3-dev libgtest-dev
          libavcodec-dev libavformat-dev libswscale-dev libavutil-dev libx264-dev ffmpeg  # movies; ffmpeg/ffprobe for its tests
          libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libosmesa6-dev libimgui-dev libstb-dev fonts-dejavu-core
          python3-matplotlib python3-numpy  # plots: tools/plot_statistics.py, tools/plot_accuracy.py
          clang-format git  # tools/check_format.sh, run by the test job (Debian 12's clang-format is version 14)
          clang  # tools/fuzz.sh: libFuzzer with ASan/UBSan, a short run in the test job
          libglfw3-dev xvfb xauth  # sandglass gui; its test runs in Xvfb
          libopenmpi-dev openmpi-bin)  # mpirun -n K sandglass study
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then sudo=""
  elif command -v sudo >/dev/null; then sudo="sudo"
  else echo "bootstrap: need root or sudo to install: ${missing[*]}" >&2; exit 1
  fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# ---- build ---------------------------------------------------------------------------------------
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --parallel "$(nproc)"

# ---- the job -------------------------------------------------------------------------------------
case "$job" in
  demo)
    # The default hopper with a movie of its discharge (30 frames per simulated second, real time).
    "$build/bin/sandglass" run --overwrite --out "$root/sandglass-output/hopper_default" \
      --movie "$root/sandglass-output/hopper_default/discharge.mp4" --fps 30 --size 1280x720
    ;;
  test)
    # The layout of the C/C++/CUDA sources (.clang-format; tools/format_pending.txt lists the files not
    # formatted yet); a file out of shape fails the job.
    "$root/tools/check_format.sh"
    # One test at a time: several tests use all cores through OpenMP, and OpenMP slows down badly
    # when its threads must share cores with another process.
    ctest --test-dir "$build" --output-on-failure --timeout 900
    # The readers of user files (scenes, snapshots) under libFuzzer for 30 s each; a crash fails the job.
    "$root/tools/fuzz.sh" 30
    ;;
esac
