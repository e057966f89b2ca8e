#!/usr/bin/env bash
# Fuzzes the readers of user files with libFuzzer (clang, ASan + UBSan): the scene loader, the VTU
# reader and the checkpoint reader, SECONDS each (default 30), from a corpus seeded with every scene of
# assets/ and tests/data/, fuzz/corpus/, and checkpoints the checkpoint target writes with this build. Builds build/fuzz first. Prints each target's executions; exits non-zero on a
# crash, a sanitizer report, a leak, an input slower than 10 s or one using more than 2 GiB, and keeps
# the input that did it in build/fuzz/artifacts/.
#   tools/fuzz.sh [SECONDS]
set -euo pipefail
seconds=${1:-30}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build/fuzz"
command -v clang++ >/dev/null || { echo "fuzz: clang++ is needed (Debian package clang)" >&2; exit 1; }
CXX=clang++ CC=clang cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSANDGLASS_FUZZ=ON >/dev/null
cmake --build "$build" --parallel "$(nproc)" >/dev/null

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/scene" "$work/vtu" "$work/checkpoint" "$build/artifacts"
find "$root/assets" "$root/tests/data" -name '*.toml' -exec cp {} "$work/scene/" \;
cp "$root"/fuzz/corpus/vtu/* "$work/vtu/"
status=0
for target in scene_loader vtu_reader checkpoint; do
  corpus="$work/${target%%_*}"
  # The checkpoint target writes its seeds (checkpoints of this build) into its corpus first.
  seeds=""
  [ "$target" = checkpoint ] && seeds="$corpus"
  log="$build/fuzz_$target.log"
  if SANDGLASS_FUZZ_SEEDS="$seeds" "$build/bin/fuzz_$target" "$corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -artifact_prefix="$build/artifacts/${target}_" -print_final_stats=1 > "$log" 2>&1; then
    verdict="no crash"
  else
    verdict="FAILED (see $log and $build/artifacts/)"
    status=1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  printf 'fuzz  %-13s %10s executions in %s s: %s\n' "$target" "$runs" "$seconds" "$verdict"
done
exit $status
