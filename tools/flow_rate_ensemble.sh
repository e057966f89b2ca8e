#!/usr/bin/env bash
# The flow rate of a scene as the mean over several fills (seeds), with the seed-to-seed scatter.
#
# One discharge is one chaotic trajectory: a change at round-off level (another backend, float instead
# of double, another summation order, even the step at which output falls due) gives another trajectory,
# and the rates of two trajectories differ by more than the block error of either. Comparing two codes or
# precisions therefore means comparing ensemble means, each with its standard error over seeds.
#
#   tools/flow_rate_ensemble.sh [--sandglass BIN] [--seeds N] [--first-seed S] [--jobs J] --out DIR -- RUN_ARGS...
#       runs `sandglass run RUN_ARGS --seed S --no-snapshots --out DIR/seed-S` for N seeds (J at a time),
#       writes DIR/ensemble.csv (one row per seed) and DIR/ensemble.txt (mean, scatter, standard error),
#       and prints the latter.
#   tools/flow_rate_ensemble.sh --compare A/ensemble.csv B/ensemble.csv
#       (B − A) / A with its standard error from both ensembles, and how many standard errors that is.
#
# Needs only bash and awk (it runs on the bare GPU machine). The rate of each run is summary.json's
# mean_flow_rate (the scene's fixed window; its block error is kept per row).
set -euo pipefail

die() { echo "flow_rate_ensemble: $*" >&2; exit 2; }

# mean_flow_rate.kg_per_s and .uncertainty_kg_per_s, wall_seconds and seed of a summary.json.
read_summary() {
  awk '
    /"wall_seconds"/ { gsub(/[",]/, ""); wall = $2 }
    /^ *"seed":/ && !seed_seen { gsub(/[",]/, ""); seed = $2; seed_seen = 1 }
    /"mean_flow_rate"/ { in_rate = 1 }
    in_rate && /"valid"/ { gsub(/[",]/, ""); valid = $2 }
    in_rate && /"kg_per_s"/ && !/uncertainty/ { gsub(/[",]/, ""); rate = $2 }
    in_rate && /"uncertainty_kg_per_s"/ { gsub(/[",]/, ""); err = $2; in_rate = 0 }
    END { if (valid != "true" || rate == "") exit 1; printf "%s,%s,%s,%s\n", seed, rate, err, wall }
  ' "$1"
}

# ensemble.csv → "n mean sd sem" of the rate column.
stats() {
  awk -F, 'NR > 1 { n++; x[n] = $2; s += $2 }
    END { if (n < 1) exit 1; m = s / n; for (i = 1; i <= n; i++) v += (x[i] - m) ^ 2
          sd = n > 1 ? sqrt(v / (n - 1)) : 0; sem = n > 1 ? sd / sqrt(n) : 0
          printf "%d %.8g %.8g %.8g\n", n, m, sd, sem }' "$1"
}

if [ "${1:-}" = "--compare" ]; then
  [ $# -eq 3 ] || die "--compare needs two ensemble.csv files"
  for f in "$2" "$3"; do [ -r "$f" ] || die "$f: cannot be read"; done
  sa=$(stats "$2") || die "$2: no rows"
  sb=$(stats "$3") || die "$3: no rows"
  read -r na ma sda ea <<<"$sa"
  read -r nb mb sdb eb <<<"$sb"
  [ "$na" -ge 2 ] && [ "$nb" -ge 2 ] || die "each ensemble needs at least 2 seeds for a standard error"
  awk -v m="$ma" 'BEGIN { exit !(m > 0) }' || die "$2: the mean rate is $ma kg/s; a relative difference needs a mean > 0"
  awk -v ma="$ma" -v ea="$ea" -v na="$na" -v mb="$mb" -v eb="$eb" -v nb="$nb" -v A="$2" -v B="$3" 'BEGIN {
    d = mb / ma - 1; e = sqrt((eb / ma) ^ 2 + (mb * ea / ma / ma) ^ 2)
    printf "A            %s: %.6g ± %.2g kg/s (%d seeds)\n", A, ma, ea, na
    printf "B            %s: %.6g ± %.2g kg/s (%d seeds)\n", B, mb, eb, nb
    if (e > 0) printf "difference   (B - A) / A = %+.2f %% ± %.2f %% (%.1f standard errors)\n", 100 * d, 100 * e, d / e
    else printf "difference   (B - A) / A = %+.2f %% (no standard error: every seed gave the same rate; does the scene have any randomness?)\n", 100 * d }'
  exit 0
fi

sandglass=${SANDGLASS_CLI:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/build/release/bin/sandglass}
seeds=4 first=1 jobs=1 out=
value() { [ $# -ge 2 ] && [ -n "$2" ] && [[ $2 != --* ]] || die "$1 needs a value"; }
while [ $# -gt 0 ]; do
  case $1 in
    --sandglass) value "$@"; sandglass=$2; shift 2 ;;
    --seeds) value "$@"; seeds=$2; shift 2 ;;
    --first-seed) value "$@"; first=$2; shift 2 ;;
    --jobs) value "$@"; jobs=$2; shift 2 ;;
    --out) value "$@"; out=$2; shift 2 ;;
    --) shift; break ;;
    *) die "unknown option \"$1\"; options: --sandglass BIN --seeds N --first-seed S --jobs J --out DIR -- RUN_ARGS" ;;
  esac
done
for v in seeds:$seeds first-seed:$first jobs:$jobs; do
  [[ ${v#*:} =~ ^[0-9]{1,15}$ ]] || die "--${v%%:*} ${v#*:}: give a whole number"
done
seeds=$((10#$seeds)) first=$((10#$first)) jobs=$((10#$jobs))  # decimal, also with leading zeros
[ "$seeds" -ge 2 ] || die "--seeds $seeds: give at least 2 (one seed has no scatter)"
[ "$jobs" -ge 1 ] || die "--jobs 0: give at least 1"
[ -n "$out" ] || die "--out DIR is required"
sandglass=$(command -v "$sandglass") || die "$sandglass: not an executable (build it, or give --sandglass)"
mkdir -p "$out"

# Runs in flight: their pids and seeds. On a failure (or an interrupt) the others are stopped.
pids=() pid_seeds=()
trap 'rc=$?; [ ${#pids[@]} -eq 0 ] || kill "${pids[@]}" 2>/dev/null || true; exit $rc' EXIT
wait_oldest() {
  wait "${pids[0]}" || die "the run of seed ${pid_seeds[0]} failed, see $out/seed-${pid_seeds[0]}.log"
  pids=("${pids[@]:1}") pid_seeds=("${pid_seeds[@]:1}")
}
for ((s = first; s < first + seeds; s++)); do
  "$sandglass" run "$@" --seed "$s" --no-snapshots --out "$out/seed-$s" >"$out/seed-$s.log" 2>&1 &
  pids+=($!) pid_seeds+=("$s")
  [ "${#pids[@]}" -lt "$jobs" ] || wait_oldest
done
while [ ${#pids[@]} -gt 0 ]; do wait_oldest; done

tmp=$(mktemp "$out/.ensemble.csv.XXXXXX")
echo "seed,flow_rate_kg_s,block_uncertainty_kg_s,wall_s" >"$tmp"
for ((s = first; s < first + seeds; s++)); do
  read_summary "$out/seed-$s/summary.json" >>"$tmp" || { rm -f "$tmp"; die "seed $s: no valid flow rate in $out/seed-$s/summary.json"; }
done
chmod 644 "$tmp" && mv "$tmp" "$out/ensemble.csv"
st=$(stats "$out/ensemble.csv") || die "$out/ensemble.csv: no rows"
read -r n m sd sem <<<"$st"
tmp=$(mktemp "$out/.ensemble.txt.XXXXXX")
{
  echo "run          sandglass run $* (seeds $first … $((first + seeds - 1)))"
  awk -F, 'NR > 1 { printf "seed %-7s %.6g ± %.2g kg/s (block error), %.1f s wall\n", $1, $2, $3, $4 }' "$out/ensemble.csv"
  awk -v n="$n" -v m="$m" -v sd="$sd" -v e="$sem" 'BEGIN {
    printf "ensemble     %.6g ± %.2g kg/s (mean ± standard error of %d seeds; one run scatters by %.2g kg/s = %.1f %%)\n",
           m, e, n, sd, 100 * sd / m }'
} >"$tmp"
chmod 644 "$tmp" && mv "$tmp" "$out/ensemble.txt"
cat "$out/ensemble.txt"
