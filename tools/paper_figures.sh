#!/usr/bin/env bash
# Regenerates the statistics of the seed paper (Lin et al., Physica A 2014) for the default scene: the
# run's fields, the three arch contours and the centre-line free-fall test (D0 = 6 d), a Beverloo sweep
# over several outlet widths with its fit, and every plot.
#
#   tools/paper_figures.sh [--stage all|simulate|plot] [--backend cpu|cuda|auto] [--time T] [--out DIR]
#                          [--outlets LIST] [--threads N] [--sandglass PATH]
#
# Two stages that can run on different machines: `simulate` needs only the sandglass binary (e.g. on
# the GPU machine, --backend cuda); `plot` needs only /usr/bin/python3 with python3-matplotlib and
# reads what `simulate` wrote into DIR (copy DIR across in between). `all` (the default) runs both.
#   DIR/run/     sandglass run of the default scene: fields.csv, arch.csv, centerline.csv, summary.json,
#                then discharge.png, fields.png, centerline.png
#   DIR/sweep/   sandglass sweep --outlet LIST: sweep.csv, beverloo.csv, beverloo.json, outlet_*/,
#                then beverloo.png, arch_heights.png and each outlet's discharge.png, fields.png, centerline.png
#
# Default outlets 4d,5d,6d,8d,10d: the default hopper is L = 40 d wide and its 3,000 grains fill it
# about 22 d deep. Beverloo's law holds while the bed stays deeper than about two outlet widths and the
# side walls are more than an outlet width from the outlet edges; at 10 d the bed is ~17 d deep while
# discharging (grains in flight after recycling), at 12 d and 16 d it would be shallower than 1.5 D0 and
# the rate would depend on the fill. Below 4 d the outlet clogs now and then. Wider outlets need a
# scene with more grains (pass it through SANDGLASS_SCENE).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
stage=all backend=auto time="" out="sandglass-output/paper-figures" outlets="4d,5d,6d,8d,10d" threads=""
sandglass="$root/build/release/bin/sandglass"
scene=${SANDGLASS_SCENE:-}

usage() { sed -n '6,8p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 64; }
need_value() { [ $# -ge 2 ] && [ -n "$2" ] || { echo "paper_figures: $1 needs a value" >&2; usage; }; }
while [ $# -gt 0 ]; do
  case "$1" in
    --stage) need_value "$@"; stage=$2; shift 2 ;;
    --backend) need_value "$@"; backend=$2; shift 2 ;;
    --time) need_value "$@"; time=$2; shift 2 ;;
    --out) need_value "$@"; out=$2; shift 2 ;;
    --outlets) need_value "$@"; outlets=$2; shift 2 ;;
    --threads) need_value "$@"; threads=$2; shift 2 ;;
    --sandglass) need_value "$@"; sandglass=$2; shift 2 ;;
    -h|--help) usage ;;
    *) echo "paper_figures: unknown argument $1" >&2; usage ;;
  esac
done
case "$stage" in all|simulate|plot) ;; *) echo "paper_figures: --stage $stage: use all, simulate or plot" >&2; exit 64 ;; esac
case "$backend" in cpu|cuda|auto) ;; *) echo "paper_figures: --backend $backend: use cpu, cuda or auto" >&2; exit 64 ;; esac

simulate() {
  [ -x "$sandglass" ] || { echo "paper_figures: $sandglass is not an executable (build first, or --sandglass PATH)" >&2; exit 1; }
  local common=(--backend "$backend")
  [ -n "$time" ] && common+=(--time "$time")
  [ -n "$threads" ] && common+=(--threads "$threads")
  mkdir -p "$out"
  echo "== run: default scene, fields, arches, centre line -> $out/run"
  "$sandglass" run ${scene:+"$scene"} "${common[@]}" --no-snapshots --overwrite --out "$out/run"
  echo "== sweep: outlets $outlets -> $out/sweep"
  "$sandglass" sweep ${scene:+"$scene"} --outlet "$outlets" "${common[@]}" --out "$out/sweep"
}

plot() {
  for d in "$out/run" "$out/sweep"; do
    [ -d "$d" ] || { echo "paper_figures: $d is missing: run the simulate stage first (--stage simulate)" >&2; exit 1; }
  done
  echo "== plots"
  "$root/tools/plot_statistics.py" "$out/run"
  "$root/tools/plot_statistics.py" "$out/sweep"
}

start=$SECONDS
case "$stage" in
  simulate) simulate ;;
  plot) plot ;;
  all) simulate; plot ;;
esac
echo "paper_figures: stage $stage done in $((SECONDS - start)) s, outputs in $out"
