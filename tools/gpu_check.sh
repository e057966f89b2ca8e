#!/usr/bin/env bash
# Runs on the GPU machine (see docs/benchmarks.md for how it is sent there): the GPU tests, the
# whole suite on the CUDA build, and the benchmarks, then prints a short table last.
#   tools/gpu_bundle.sh && device run: tools/gpu_check.sh [BUILD_DIR], carrying BUILD_DIR/bin
#   (default build/release, built on the development machine with nvcc)
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build/release}
out=${OUT:-$root/gpu-check-output}
mkdir -p "$out"
export SANDGLASS_SOURCE_DIR=$root SANDGLASS_CLI=$build/bin/sandglass
# The GPU machine has no Debian packages: tools/gpu_bundle.sh copies the few shared libraries the
# binaries need next to them.
[ -d "$build/bin/lib" ] && export LD_LIBRARY_PATH="$build/bin/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$out/gpu.txt"

status=()
run() {  # name, command...
  local name=$1; shift
  local t0=$(date +%s%N)
  "$@" >"$out/$name.log" 2>&1
  local rc=$?
  local ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  status+=("$(printf '%-28s %-8s %8d ms' "$name" "$([ $rc -eq 0 ] && echo pass || echo FAIL:$rc)" "$ms")")
  tail -n 3 "$out/$name.log"
}

run gpu-tests "$build/bin/sandglass_tests" --gtest_filter='Cuda*:*Gpu*:*gpu*'
run all-tests "$build/bin/sandglass_tests"
run validate-double "$build/bin/sandglass" validate --backend cuda --precision double --out "$out/validate-double"
run validate-float "$build/bin/sandglass" validate --backend cuda --precision float --out "$out/validate-float"
run bench "$build/bin/sandglass" bench --backend cuda --json "$out/bench.json"
[ "${PROFILE:-0}" = 1 ] && SANDGLASS_PROFILE=1 run bench-profile "$build/bin/sandglass" bench --backend cuda --only silo_1m/settled

echo
echo "== GPU check: $(cat "$out/gpu.txt") =="
printf '%s\n' "${status[@]}"
grep -h "max |x_cpu - x_gpu|\|float vs double" "$out/gpu-tests.log" | sed 's/^/  /'
for v in validate-double validate-float; do grep -iE "^(summary|result|passed|failed)|cases" "$out/$v.log" | tail -2 | sed "s/^/  $v: /"; done
[ -f "$out/bench.log" ] && grep -B1 -A50 "^scene" "$out/bench.log" | sed 's/^/  /'
[ -f "$out/bench-profile.log" ] && grep -A50 "^scene" "$out/bench-profile.log" | sed 's/^/  profile: /'
exit 0
