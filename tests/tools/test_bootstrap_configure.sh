#!/usr/bin/env bash
# ctest Bootstrap.JobsConfigureInEitherOrder: the jobs of tools/bootstrap.sh share one build folder,
# so each must leave it as it would configure it alone. Configures only (SANDGLASS_BOOTSTRAP_CONFIGURE_ONLY,
# nothing installed or built), in throw-away folders under SCRATCH_DIR:
#   A: demo, then test    against B: test alone
#   A: then demo again    against C: demo alone
# "As it would alone" is what gets compiled, and how: compile_commands.json (every source or unity
# unit with its full command line), the folder's own path taken out.
#   test_bootstrap_configure.sh SOURCE_DIR SCRATCH_DIR
set -euo pipefail

src=${1:?usage: test_bootstrap_configure.sh SOURCE_DIR SCRATCH_DIR}
scratch=${2:?usage: test_bootstrap_configure.sh SOURCE_DIR SCRATCH_DIR}
rm -rf "$scratch"
mkdir -p "$scratch"

configure() {  # FOLDER JOB
  if ! SANDGLASS_BOOTSTRAP_CONFIGURE_ONLY=1 SANDGLASS_BUILD_DIR="$scratch/$1" "$src/tools/bootstrap.sh" "$2" \
      >"$scratch/$1.log" 2>&1; then
    echo "FAIL: tools/bootstrap.sh $2 did not configure $scratch/$1:"
    cat "$scratch/$1.log"
    exit 1
  fi
}

compiled() {  # FOLDER: the compile commands, sorted, with the folder's path as BUILD
  sed "s|$scratch/$1|BUILD|g" "$scratch/$1/compile_commands.json" | grep -E '"(command|file)"' | sort
}

same() {  # FOLDER_A FOLDER_B WHAT
  if ! diff <(compiled "$1") <(compiled "$2") >"$scratch/diff.txt"; then
    echo "FAIL: $3 compiles other sources, or with other flags, than the job alone:"
    head -40 "$scratch/diff.txt"
    exit 1
  fi
}

configure A demo
configure A test
configure B test
same A B "demo then test"
grep -q '"file": ".*Unity/unity_[0-9]*_cxx.cxx"' "$scratch/B/compile_commands.json" ||
  { echo "FAIL: the test job's build is not a unity build"; exit 1; }
grep -q "tests/CMakeFiles/sandglass_tests.dir" "$scratch/B/compile_commands.json" ||
  { echo "FAIL: the test job does not build the tests"; exit 1; }
configure A demo
configure C demo
same A C "test then demo"
echo "ok: demo and test configure build/release in either order as each alone"
