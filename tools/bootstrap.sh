#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine for Sandglass, builds it (Release) and runs one job:
#   tools/bootstrap.sh demo   install what is missing, build, run the default hopper demo
#   tools/bootstrap.sh test   install what is missing, build, check the formatting, run the whole test suite
#   tools/bootstrap.sh build  install what is missing and build
# Packages are installed with apt-get, as root or through sudo. The build goes to build/release
# (SANDGLASS_BUILD_DIR=DIR: to DIR). SANDGLASS_BOOTSTRAP_CONFIGURE_ONLY=1 stops after configuring, with
# nothing installed (tests/tools/test_bootstrap_configure.sh).
set -euo pipefail

job=${1:-}
case "$job" in demo|test|build) ;; *) echo "usage: $0 demo|test|build" >&2; exit 64 ;; esac

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${SANDGLASS_BUILD_DIR:-$root/build/release}
configure_only=${SANDGLASS_BOOTSTRAP_CONFIGURE_ONLY:-0}

# ---- Debian packages ------------------------------------------------------------------------------
# The demo's: what the README's commands need to build and run (`sandglass run --movie`, `sandglass
# gui`, also in a virtual X server, and the plots). The other jobs add the test suite's tools and MPI.
packages=(cmake ninja-build g++ pkg-config
          libtomlplusplus-dev libcli11-dev libglm-dev libeigen3-dev nlohmann-json3-dev
          libavcodec-dev libavformat-dev libswscale-dev libavutil-dev libx264-dev  # movies
          libegl-dev libgl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri libosmesa6-dev libimgui-dev libstb-dev fonts-dejavu-core
          libglfw3-dev xvfb xauth  # sandglass gui, and xvfb-run for a machine without a display
          python3-matplotlib python3-numpy)  # plots: tools/plot_statistics.py, tools/plot_accuracy.py
if [ "$job" != demo ]; then
  packages+=(libgtest-dev ffmpeg  # the test suite; ffmpeg/ffprobe for the movie tests
             clang-format git  # tools/check_format.sh, run by the test job (Debian 12's clang-format is version 14)
             clang  # tools/fuzz.sh: libFuzzer with ASan/UBSan, a short run in the test job
             libopenmpi-dev openmpi-bin)  # mpirun -n K sandglass study
fi
started=$SECONDS
missing=()
[ "$configure_only" = 1 ] && packages=()
for p in ${packages[@]+"${packages[@]}"}; do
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

installed=$SECONDS

# ---- build ---------------------------------------------------------------------------------------
# Every job configures build/release with all the options in which the jobs differ, so that each one
# works after any other on the same checkout. A unity build (the sources of each target compiled in a
# few large units): the Debian headers (toml++, CLI11, nlohmann/json, glm, GoogleTest) are parsed a few
# times instead of once per source file. The demo builds the one binary it runs, without the tests, and
# with the CUDA backend only where a GPU answers (nvidia-smi); the other jobs build everything nvcc
# allows.
if [ "$job" = demo ]; then
  tests=OFF cuda=OFF target=(--target sandglass)
  command -v nvidia-smi >/dev/null && nvidia-smi -L >/dev/null 2>&1 && cuda=ON
else
  tests=ON cuda=ON target=()
fi
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON \
  -DSANDGLASS_TESTS=$tests -DSANDGLASS_CUDA=$cuda >/dev/null
[ "$configure_only" = 1 ] && exit 0
cmake --build "$build" --parallel "$(nproc)" ${target[@]+"${target[@]}"}
built=$SECONDS

# ---- the job -------------------------------------------------------------------------------------
case "$job" in
  demo)
    # The default hopper, settled and discharging for its first second, with a movie (30 frames per
    # simulated second, real time) and the scene's VTK snapshots (every 0.05 s; the last,
    # snapshots/snapshot_000030.vtu at t = 1.5 s, is the README's `sandglass render` example). The whole
    # default run: sandglass run (2.5 s simulated).
    "$build/bin/sandglass" run --overwrite --time 1.5 --out "$root/sandglass-output/hopper_default" \
      --movie "$root/sandglass-output/hopper_default/discharge.mp4" --fps 30 --size auto:720
    echo "bootstrap: install $((installed - started)) s, build $((built - installed)) s, run $((SECONDS - built)) s"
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
