#!/usr/bin/env bash
# Runs on the GPU machine: GPU tests, the whole suite, validation, the simulation, render and movie
# benchmarks, a long default-scene run, then a short table last. How to send it there:
#   tools/gpu_bundle.sh      (here: the shared libraries and the font a bare GPU machine lacks, into .gpulibs/,
#                             and the stripped binaries into .gpubin/)
#   device run, carrying .gpubin, .gpulibs and .gl (the GL loader packages, see the device README;
#   without .gl, .gpulibs/egl's copy of the loader lets everything but the GPU rendering run):
#     bash tools/gpu_check.sh [PARTS]     PARTS: any of tests racecheck ensemble bench replicas study dram render movie long accuracy switches paper (default: tests bench render movie long)
# Everything it writes goes to $OUT (or gpu-check-output/). Environment switches (all optional):
#   tests:     GPU_TEST_FILTER, MEMCHECK_FILTER, MEMCHECK_S (time limit, s), SKIP_ALL_TESTS, SKIP_SANITIZER, SKIP_RACECHECK, SKIP_VALIDATE
#   racecheck: RACECHECK_FILTER, RACECHECK_S (time limit, s)
#   replicas:  REPLICAS (1,16,64,256): bench --replicas in float (and its R = 64 phases), then `run --replicas 4`
#   study:     STUDY_S (time limit, s; 420)
#   ensemble:  ENS_SEEDS (8), ENS_JOBS (1 run at a time: 4 at once on one H200 took 104 s each, 26 s per run), ENS_PRECISION ("float double"); long: LONG_TIME (6.5 s)
#   bench:     ONLY_SPECIALISATIONS;  dram: (none; needs Nsight Compute's ncu on the machine)  accuracy: ACC_PRECISION, ACC_CASES, ACC_DT, ACC_SKIN, ACC_REBUILD, ACC_REF_SEEDS, ACC_REF_FROM (a reference.json)
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$root/build/release
out=${OUT:-$root/gpu-check-output}
parts=${*:-tests bench render movie long}
mkdir -p "$out"
export SANDGLASS_SOURCE_DIR=$root SANDGLASS_CLI=$build/bin/sandglass
B=$build/bin

# ---- a bare machine: the binaries (.gpubin), GL loaders (.gl), shared libraries and the font (.gpulibs)
if [ -d "$root/.gpubin" ]; then
  mkdir -p "$B" && for f in "$root"/.gpubin/*.xz; do xz -dc "$f" >"$B/$(basename "$f" .xz)" && chmod +x "$B/$(basename "$f" .xz)"; done
fi
if [ -d "$root/.gl" ]; then for f in "$root"/.gl/*.deb; do dpkg -x "$f" /; done; ldconfig
elif [ -d "$root/.gpulibs/egl" ]; then export LD_LIBRARY_PATH=$root/.gpulibs/egl${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}; fi
if [ -f "$root/.gpulibs/libs.tar.xz" ]; then
  mkdir -p /tmp/gpulibs && for t in "$root"/.gpulibs/libs*.tar.xz; do tar -xJf "$t" -C /tmp/gpulibs; done
  export LD_LIBRARY_PATH=/tmp/gpulibs/lib/x86_64-linux-gnu:/tmp/gpulibs/usr/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
  [ -f "$root/.gpulibs/DejaVuSans.ttf" ] && mkdir -p /usr/share/fonts/truetype/dejavu &&
    cp "$root/.gpulibs/DejaVuSans.ttf" /usr/share/fonts/truetype/dejavu/
fi
[ -e /usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json ] &&
  export __EGL_VENDOR_LIBRARY_FILENAMES=/usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$out/gpu.txt"

status=()
run() {  # name, command...
  local name=$1; shift
  local t0=$(date +%s%N)
  "$@" >"$out/$name.log" 2>&1
  local rc=$?
  local ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  status+=("$(printf '%-26s %-8s %9d ms' "$name" "$([ $rc -eq 0 ] && echo pass || echo FAIL:$rc)" "$ms")")
  tail -n 2 "$out/$name.log"
}
has() { [[ " $parts " == *" $1 "* ]]; }

# compute-sanitizer ships with the CUDA toolkit, not with the driver: use it where the machine has it.
cs=$(command -v compute-sanitizer || ls /usr/local/cuda*/bin/compute-sanitizer 2>/dev/null | head -1)
racecheck() {
  # racecheck slows kernels ~100x (a 1,500-step test takes 30-60 s per precision under it): a time limit
  # and, by default, the short test of every kernel with block-shared memory of our own (the health
  # scan's and the totals' reductions) and of CUB's reduce and sort, in both precisions. The longer
  # CudaHealth.DeviceScan* (both precisions, 64 s on an H100) and CudaSampling.Totals* (double) and
  # CudaBackend.StepGraph* were clean (docs/validation.md).
  run racecheck timeout "${RACECHECK_S:-400}" "$cs" --tool racecheck --error-exitcode 9 $B/sandglass_tests \
      --gtest_filter="${RACECHECK_FILTER:-CudaHealth.ReductionsMatchTheHostAfterAFewSteps}"
}

if has tests; then
  run gpu-tests $B/sandglass_tests --gtest_filter="${GPU_TEST_FILTER:-Cuda*:GlInterop*:Gl*:RenderCli*:CliMovie*}"
  [ -z "${SKIP_ALL_TESTS:-}" ] && run all-tests $B/sandglass_tests --gtest_brief=1
  if [ -n "${SKIP_SANITIZER:-}" ]; then
    echo "compute-sanitizer: skipped (SKIP_SANITIZER)" >"$out/sanitizer.txt"
  elif [ -n "$cs" ]; then
    # Not CudaValidate (it runs the CLI as child processes, which the tool would follow), the CPU-only
    # CudaSiloScene and CudaReplicasScene, nor the timing of 768k grains in CudaReplicaThroughput; a time
    # limit, so that the parts after it still run.
    run memcheck timeout "${MEMCHECK_S:-450}" "$cs" --tool memcheck --error-exitcode 9 $B/sandglass_tests \
        --gtest_filter="${MEMCHECK_FILTER:-Cuda*:GlInterop*-CudaValidate.*:CudaSiloScene.*:CudaReplicasScene.*:CudaReplicaThroughput.*}"
    [ -z "${SKIP_RACECHECK:-}" ] && ! has racecheck && racecheck  # (the racecheck part runs it below)
  else
    echo "compute-sanitizer: not on this machine ($(ls -d /usr/local/cuda* 2>/dev/null | tr '\n' ' '))" | tee "$out/sanitizer.txt"
  fi
  if [ -z "${SKIP_VALIDATE:-}" ]; then
    run validate-double $B/sandglass validate --backend cuda --precision double --out "$out/validate-double"
    run validate-float $B/sandglass validate --backend cuda --precision float --out "$out/validate-float"
  fi
fi
if has bench; then
  if [ -z "${ONLY_SPECIALISATIONS:-}" ]; then
    run bench $B/sandglass bench --backend cuda --json "$out/bench.json"
    SANDGLASS_CUDA_GRAPH=0 run bench-stepwise $B/sandglass bench --backend cuda --only hopper_default
  fi
  # The specialised kernels (frictionless, rotation off, 2D) against the general ones on the same scenes.
  run bench-specialisations $B/sandglass bench --backend cuda --specialisations --json "$out/bench-specialisations.json"
fi
if has dram; then
  # The DRAM traffic per particle-step, measured (docs/benchmarks.md models it): Nsight Compute's byte
  # counters on the two step kernels of silo_1m/settled (float, 1M grains), stepwise so that every
  # launch is a kernel of its own. At --scale 0.05 the warm-up is 100 steps (~200 matching launches):
  # skip 220, then 4 launches with warm caches and the clocks the bench runs at. (--only also matches
  # settled-frictionless, which runs after the profiled launches.)
  ncu=$(command -v ncu || ls /usr/local/cuda*/bin/ncu /opt/nvidia/nsight-compute/*/ncu 2>/dev/null | head -1)
  if [ -n "$ncu" ]; then
    SANDGLASS_CUDA_GRAPH=0 run dram timeout 300 "$ncu" --kernel-name regex:'forces_kernel|kick_drift_kernel' \
        --launch-skip 220 --launch-count 4 --cache-control none --clock-control none \
        --metrics dram__bytes_read.sum,dram__bytes_write.sum,gpu__time_duration.sum \
        $B/sandglass bench --backend cuda --only silo_1m/settled --scale 0.05
  else
    echo "dram: no Nsight Compute (ncu) on this machine" | tee "$out/dram.log"
  fi
fi
if has render; then
  run render-1m-interop $B/sandglass bench-render --grains 1000000 --size 1920x1080 --frames 120 --backend cuda
  run render-1m-upload $B/sandglass bench-render --grains 1000000 --size 1920x1080 --frames 60 --backend cpu
  run render-1m-sync $B/sandglass bench-render --grains 1000000 --size 1920x1080 --frames 120 --backend cuda --readback-buffers 0
  run render-1m-2x $B/sandglass bench-render --grains 1000000 --size 1920x1080 --frames 120 --backend cuda --samples 2
fi
if has movie; then
  run movie-encoder $B/sandglass_movie_bench
  # The movie path against none: the default scene on the GPU for 3 s, 30 frames per simulated second at 1080p.
  run run-no-movie $B/sandglass run --overwrite --backend cuda --time 3 --no-snapshots --out "$out/run-no-movie"
  run run-movie $B/sandglass run --overwrite --backend cuda --time 3 --no-snapshots --out "$out/run-movie" \
      --movie "$out/discharge.mp4" --fps 30 --size 1920x1080
  run run-frames $B/sandglass run --overwrite --backend cuda --time 3 --no-snapshots --out "$out/run-frames" \
      --frames "$out/frames" --every 0.5 --size 1280x720
fi
if has switches; then
  # What statistics and the stability checks cost a whole run: the default scene with each switched off.
  # Alternated twice so that drift of the machine shows up as a difference between the two passes.
  for v in statistics stability; do
    { cat "$root/assets/scenes/hopper_default.toml"; printf '\n[%s]\nenabled = false\n' "$v"; } >"$out/no-$v.toml"
  done
  for pass in 1 2; do
    run sw-all-on-$pass $B/sandglass run --overwrite --backend cuda --time 3 --no-snapshots --out "$out/sw-all-on"
    run sw-no-statistics-$pass $B/sandglass run --overwrite "$out/no-statistics.toml" --backend cuda --time 3 --no-snapshots --out "$out/sw-no-stat"
    run sw-no-stability-$pass $B/sandglass run --overwrite "$out/no-stability.toml" --backend cuda --time 3 --no-snapshots --out "$out/sw-no-stab"
  done
fi
if has racecheck; then
  if [ -n "$cs" ]; then racecheck; else echo "racecheck: no compute-sanitizer on this machine" | tee -a "$out/sanitizer.txt"; fi
fi
if has ensemble; then
  # The default scene's flow rate as the mean of ENS_SEEDS fills (seeds 1 …), ENS_JOBS runs at a time (default 1) on
  # the one GPU, in float and in double: compared with the CPU ensemble (docs/benchmarks.md).
  for p in ${ENS_PRECISION:-float double}; do
    run ensemble-$p $B/sandglass ensemble --seeds "${ENS_SEEDS:-8}" --jobs "${ENS_JOBS:-1}" --out "$out/ensemble-$p" \
        -- --backend cuda --precision $p --time "${LONG_TIME:-6.5}"
    # keep each seed's summary.json (the rows' source); the fields and states are large
    find "$out/ensemble-$p" -mindepth 2 -type f ! -name summary.json -delete
  done
fi
if has replicas; then
  run bench-replicas $B/sandglass bench --backend cuda --replicas "${REPLICAS:-1,16,64,256}" --json "$out/bench_replicas.json"
  SANDGLASS_PROFILE=1 run bench-replicas-phases $B/sandglass bench --backend cuda --replicas 64
  run run-replicas $B/sandglass run --overwrite --replicas 4 --backend cuda --time 0.8 --no-snapshots --out /tmp/gpu-check-replicas
fi
if has study; then
  # The recorded study of docs/study.md (56 replicas, 200,520 grains, 9.8 s each; about 280 s on an
  # H100): its tables and plots come back, the per-replica folders do not.
  run study timeout "${STUDY_S:-420}" $B/sandglass study "$root/assets/scenes/hopper_study.toml" \
      --outlet 4d,5d,6d,8d,10d,12d,16d --seeds 8 --backend cuda --out "$out/study"
  [ -d "$out/study" ] && find "$out/study" -mindepth 2 -type f -size +2M -delete
fi
if has long; then
  # The same run as the CPU reference in docs/benchmarks.md (run --time 6.5: W over [0.9, 6.5] s).
  run long-float $B/sandglass run --overwrite --backend cuda --time "${LONG_TIME:-6.5}" --no-snapshots --out "$out/long-float"
  run long-double $B/sandglass run --overwrite --backend cuda --precision double --time "${LONG_TIME:-6.5}" --no-snapshots --out "$out/long-double"
fi
if has accuracy; then
  # Run time against error on the GPU (docs/accuracy.md): the impact benchmarks, then the default hopper
  # against a double reference at 0.02 T_R. accuracy.csv is rewritten after every hopper run.
  # ACC_REF_FROM: the reference.json of an earlier call (carried back in), so that a sweep split over
  # calls compares every row with one reference.
  if [ -n "${ACC_REF_FROM:-}" ]; then reference=(--reference-from "$ACC_REF_FROM")
  else reference=(--reference-dt 0.02 --reference-seeds "${ACC_REF_SEEDS:-1}"); fi
  run accuracy $B/sandglass accuracy --backend cuda --precision "${ACC_PRECISION:-float,double}" \
      --cases "${ACC_CASES:-impact,hopper}" --dt "${ACC_DT:-0.05,0.1,0.2,0.3,0.5}" --skin "${ACC_SKIN:-0.15,0.3,0.6}" \
      --rebuild "${ACC_REBUILD:-0.5}" "${reference[@]}" --no-plot --out "$out/accuracy"
fi
if has paper; then
  run paper bash "$root/tools/paper_figures.sh" --stage simulate --backend cuda --time "${PAPER_TIME:-6.5}" \
      --out "$out/paper" --sandglass $B/sandglass
  (cd "$out" && tar -czf paper.tar.gz paper && rm -rf paper)
fi

echo
echo "== GPU check: $(cat "$out/gpu.txt") =="
printf '%s\n' "${status[@]}"
[ -f "$out/gpu-tests.log" ] && grep -h "max |x_cpu - x_gpu|\|kernel vs CPU\|float vs double\|interop vs host\|list growths" "$out/gpu-tests.log" | sed 's/^/  /'
[ -f "$out/sanitizer.txt" ] && sed 's/^/  /' "$out/sanitizer.txt"
[ -f "$out/all-tests.log" ] && grep -E "^\[  (PASSED|FAILED|SKIPPED) " "$out/all-tests.log" | sed 's/^/  all-tests: /'
for v in validate-double validate-float; do [ -f "$out/$v.log" ] && grep -iE "cases|passed|failed" "$out/$v.log" | tail -1 | sed "s/^/  $v: /"; done
[ -f "$out/bench.log" ] && grep -A50 "^scene" "$out/bench.log" | sed 's/^/  /'
[ -f "$out/bench-stepwise.log" ] && tail -1 "$out/bench-stepwise.log" | sed 's/^/  stepwise: /'
[ -f "$out/bench-specialisations.log" ] && grep -A20 "^scene" "$out/bench-specialisations.log" | sed 's/^/  /'
for r in render-1m-interop render-1m-sync render-1m-2x render-1m-upload movie-encoder; do [ -f "$out/$r.log" ] && tail -2 "$out/$r.log" | sed "s/^/  $r: /"; done
for p in ${ENS_PRECISION:-float double}; do [ -f "$out/ensemble-$p/ensemble.txt" ] && sed "s/^/  ensemble-$p: /" "$out/ensemble-$p/ensemble.txt"; done
[ -f "$out/dram.log" ] && grep -E "forces_kernel|kick_drift_kernel|dram__bytes|gpu__time_duration|no Nsight|ERR" "$out/dram.log" | sed 's/^/  dram: /'
[ -f "$out/racecheck.log" ] && grep -E "RACECHECK SUMMARY|hazard|PASSED|FAILED" "$out/racecheck.log" | sed 's/^/  racecheck: /'
[ -f "$out/accuracy.log" ] && grep -E "^(accuracy|wrote) " "$out/accuracy.log" | sed 's/^/  /'
[ -f "$out/study.log" ] && grep -E "^(study|wrote|done)" "$out/study.log" | sed 's/^/  study: /'
for r in run-no-movie run-movie run-frames long-float long-double sw-all-on-1 sw-no-statistics-1 sw-no-stability-1 sw-all-on-2 sw-no-statistics-2 sw-no-stability-2; do [ -f "$out/$r.log" ] && grep -E "^done|^flow rate|^movie" "$out/$r.log" | sed "s/^/  $r: /"; done
# Only a few files come back from the device machine: everything but the movie and the frames goes
# into one tarball (tar -xzf gpu-check.tar.gz), the rest is removed.
(cd "$out" && tar -czf /tmp/gpu-check.tar.gz --exclude=./frames --exclude='*.mp4' . &&
  find . -mindepth 1 -maxdepth 1 ! -name '*.mp4' -exec rm -rf {} + && mv /tmp/gpu-check.tar.gz .)
exit 0
