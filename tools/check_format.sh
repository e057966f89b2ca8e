#!/usr/bin/env bash
# Checks the layout of Sandglass's C/C++/CUDA sources against .clang-format with clang-format 14.
#   tools/check_format.sh                  every tracked source except those in tools/format_pending.txt (CI)
#   tools/check_format.sh --changed BASE   the sources added or modified between git rev BASE (its merge base
#                                          with HEAD) and the working tree: untracked, not ignored files
#                                          included, pending ones too
#   tools/check_format.sh FILE...          these files
#   --fix                                  format the files it would check instead, and drop the entries of
#                                          tools/format_pending.txt that are gone or clean
# tools/format_pending.txt lists the files not formatted yet (one path a line, # comments). A listed file
# that no longer exists or is already clean is an error: the list only shrinks.
# Exit status: 0 clean, 1 files to format or stale pending entries, 2 usage error or no clang-format 14.
# Reads the repository this script is in; writes nothing, except the formatted files and the list with --fix.
# CLANG_FORMAT=/path/to/clang-format-14 picks the binary (default: clang-format-14, then clang-format).
set -euo pipefail

readonly required_major=14
readonly pending_list=tools/format_pending.txt
readonly diff_lines=12  # lines of each file's diff that are shown
readonly source_regex='\.(c|cc|cpp|cxx|h|hh|hpp|cu|cuh)$'

usage() {
  echo "usage: $0 [--fix] [--changed BASE | FILE...]" >&2
  exit 2
}

fix=0
base=""
files_given=()
while [ $# -gt 0 ]; do
  case "$1" in
    --fix) fix=1 ;;
    --changed) [ $# -ge 2 ] || usage; base=$2; shift ;;
    --changed=*) base=${1#--changed=} ;;
    -h|--help) sed -n '2,13s/^# \{0,1\}//p' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) echo "check_format: unknown option $1" >&2; usage ;;
    *) files_given+=("$1") ;;
  esac
  shift
done
[ -n "$base" ] && [ ${#files_given[@]} -gt 0 ] && usage

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
caller_dir=$PWD
root=$(git -C "$script_dir" rev-parse --show-toplevel 2>&1) || {
  echo "check_format: the sources are found with git, which says about $script_dir: $root" >&2
  exit 2
}
cd "$root"
[ -f .clang-format ] || { echo "check_format: $root/.clang-format is missing" >&2; exit 2; }

# ---- clang-format 14, exactly: other major versions lay out the same code differently -------------
if [ -n "${CLANG_FORMAT:-}" ]; then
  cf=$CLANG_FORMAT
  command -v "$cf" >/dev/null || {
    echo "check_format: CLANG_FORMAT=$cf is not a program" >&2
    exit 2
  }
else
  cf=""
  for c in clang-format-$required_major clang-format; do
    if command -v "$c" >/dev/null; then cf=$c; break; fi
  done
  [ -n "$cf" ] || {
    echo "check_format: clang-format is not installed; the layout is checked with clang-format $required_major" \
         "(Debian 12: apt-get install clang-format; elsewhere install clang-format-$required_major or set CLANG_FORMAT)" >&2
    exit 2
  }
fi
cf_version=$("$cf" --version 2>/dev/null || true)
cf_major=$(printf '%s\n' "$cf_version" | sed -n 's/.*clang-format version \([0-9][0-9]*\)\..*/\1/p' | head -n 1)
if [ "$cf_major" != "$required_major" ]; then
  echo "check_format: $cf is ${cf_version:-not clang-format}; the layout is pinned to clang-format" \
       "$required_major (other major versions format the same code differently): install clang-format-$required_major" \
       "(Debian 12's clang-format) or set CLANG_FORMAT to one" >&2
  exit 2
fi

# ---- which files ----------------------------------------------------------------------------------
declare -A pending=()  # path -> line number in the list
pending_order=()
if [ -f "$pending_list" ]; then
  n=0
  while IFS= read -r line || [ -n "$line" ]; do
    n=$((n + 1))
    line=${line%%#*}
    line=${line#"${line%%[![:space:]]*}"}
    line=${line%"${line##*[![:space:]]}"}
    [ -n "$line" ] || continue
    [ -n "${pending[$line]:-}" ] && continue
    pending[$line]=$n
    pending_order+=("$line")
  done < "$pending_list"
fi

mapfile -d '' tracked < <(git ls-files -z | grep -zE "$source_regex" || true)
declare -A is_tracked=()
for f in "${tracked[@]}"; do is_tracked[$f]=1; done

mode=all
check=()
if [ -n "$base" ]; then
  mode=changed
  git rev-parse --verify --quiet "$base^{commit}" >/dev/null || {
    echo "check_format: --changed $base: not a git revision" >&2
    exit 2
  }
  # From where HEAD left BASE (BASE itself when it is an ancestor of HEAD), so that commits BASE gained
  # since (a main branch that moved on) do not count as changes here.
  since=$(git merge-base "$base" HEAD) || {
    echo "check_format: --changed $base: it has no common history with HEAD" >&2
    exit 2
  }
  since_text=$base
  [ "$since" = "$(git rev-parse "$base^{commit}")" ] || since_text="$base, from their merge base ${since:0:10}"
  mapfile -d '' check < <({ git diff --name-only --no-renames --diff-filter=d -z "$since" --
                            git ls-files --others --exclude-standard -z; } | grep -zE "$source_regex" | sort -zu || true)
elif [ ${#files_given[@]} -gt 0 ]; then
  mode=given
  for f in "${files_given[@]}"; do
    # Paths as given are relative to where the script was called from.
    abs=$(cd "$caller_dir" && realpath -m -- "$f")
    case "$abs" in "$root"/*) check+=("${abs#"$root"/}") ;; *) echo "check_format: $f is outside $root" >&2; exit 2 ;; esac
  done
else
  for f in "${tracked[@]}"; do [ -n "${pending[$f]:-}" ] || check+=("$f"); done
fi

# ---- check (or fix) -------------------------------------------------------------------------------
# unformatted FILE...: sets `found` to those of the files that clang-format would change. One
# clang-format process for all of them (a process per file takes ~0.1 s each).
unformatted() {
  found=()
  [ $# -gt 0 ] || return 0
  local out rc=0
  out=$(printf '%s\0' "$@" | xargs -0 "$cf" --style=file --dry-run --ferror-limit=1 -- 2>&1) || rc=$?
  if [ $rc != 0 ]; then
    { echo "check_format: $cf failed:"; printf '%s\n' "$out" | head -n 20; } >&2
    exit 2
  fi
  local -A asked=() seen=()
  local f
  for f in "$@"; do asked[$f]=1; done
  while IFS= read -r f; do
    if [ -z "${asked[$f]:-}" ] || [ -n "${seen[$f]:-}" ]; then continue; fi
    seen[$f]=1
    found+=("$f")
  done < <(printf '%s\n' "$out" | sed -nE 's/:[0-9]+:[0-9]+: (warning|error): code should be clang-formatted.*//p')
}

# plural N WORD: "1 file", "2 files"
plural() { if [ "$1" = 1 ]; then echo "$1 $2"; else echo "$1 ${2}s"; fi; }

report_bad() {
  local f=$1 d changed
  d=$(diff -u --label "$f" --label "$f (clang-format $required_major)" -- "$f" <("$cf" --style=file -- "$f") || true)
  changed=$(printf '%s\n' "$d" | tail -n +3 | grep -c '^[-+]' || true)
  echo "$f: not formatted ($changed lines differ)${pending[$f]:+; it is listed in $pending_list}"
  printf '%s\n' "$d" | head -n $((diff_lines + 2)) | sed 's/^/    /'
  [ "$(printf '%s\n' "$d" | wc -l)" -le $((diff_lines + 2)) ] || echo "    ..."
}

existing=()
for f in "${check[@]}"; do
  if [ -f "$f" ]; then existing+=("$f")
  elif [ "$mode" = given ]; then echo "check_format: $f: no such file" >&2; exit 2
  fi
done
checked=${#existing[@]}

# Every pending entry must still exist and still need formatting (the latter tested on a full check,
# or when the entry is one of the files checked).
declare -A stale=()  # pending entry -> why it must leave the list
declare -A is_checked=()
for f in "${existing[@]}"; do is_checked[$f]=1; done
pending_to_test=()
for f in "${pending_order[@]}"; do
  if [ ! -f "$f" ]; then stale[$f]="no longer exists"
  elif [ -z "${is_tracked[$f]:-}" ]; then stale[$f]="is not a tracked C/C++/CUDA source"
  elif [ "$mode" = all ] && [ -z "${is_checked[$f]:-}" ]; then pending_to_test+=("$f")
  fi
done

unformatted "${existing[@]}" "${pending_to_test[@]}"
declare -A is_bad=()
for f in "${found[@]}"; do is_bad[$f]=1; done
bad_files=()
for f in "${existing[@]}"; do [ -z "${is_bad[$f]:-}" ] || bad_files+=("$f"); done
for f in "${pending_to_test[@]}"; do [ -n "${is_bad[$f]:-}" ] || stale[$f]="is already formatted"; done

unsettled=()
if [ $fix = 1 ] && [ ${#bad_files[@]} -gt 0 ]; then
  printf '%s\0' "${bad_files[@]}" | xargs -0 "$cf" --style=file -i --
  printf 'formatted %s\n' "${bad_files[@]}"
  unformatted "${bad_files[@]}"
  unsettled=("${found[@]}")
  for f in "${unsettled[@]}"; do
    echo "$f: clang-format does not settle on a layout (a second run changes it again):" \
         "put // clang-format off / on around that part"
  done
  for f in "${bad_files[@]}"; do is_bad[$f]=""; done
  for f in "${unsettled[@]}"; do is_bad[$f]=1; done
fi
for f in "${existing[@]}"; do
  [ -z "${pending[$f]:-}" ] || [ -n "${is_bad[$f]:-}" ] || stale[$f]="is formatted"
done

if [ $fix = 1 ]; then
  if [ ${#stale[@]} -gt 0 ]; then
    tmp="$pending_list.tmp.$$"
    awk -v drop="$(printf '%s\n' "${!stale[@]}")" '
      BEGIN { n = split(drop, d, "\n"); for (i = 1; i <= n; i++) gone[d[i]] = 1 }
      { p = $0; sub(/#.*/, "", p); gsub(/^[ \t]+|[ \t]+$/, "", p); if (!(p in gone)) print }' "$pending_list" > "$tmp"
    mv -- "$tmp" "$pending_list"
    for f in "${pending_order[@]}"; do
      [ -z "${stale[$f]:-}" ] || echo "removed $f from $pending_list (it ${stale[$f]})"
    done
  fi
  echo "check_format: formatted ${#bad_files[@]} of $(plural "$checked" file)${stale[*]:+, removed ${#stale[@]} entries from $pending_list}"
  [ ${#unsettled[@]} = 0 ] || exit 1
  exit 0
fi

for f in "${bad_files[@]}"; do report_bad "$f"; done
bad=${#bad_files[@]}

for f in "${pending_order[@]}"; do
  [ -z "${stale[$f]:-}" ] || echo "$pending_list:${pending[$f]}: $f ${stale[$f]}: remove it from $pending_list"
done
case "$mode" in
  changed) what="$(plural "$checked" "changed file") (since $since_text)" ;;
  *) what=$(plural "$checked" file) ;;
esac
if [ "$bad" = 0 ] && [ ${#stale[@]} = 0 ]; then
  skipped=""
  [ "$mode" != all ] || [ ${#pending_order[@]} = 0 ] ||
    skipped="; $(plural ${#pending_order[@]} file) in $pending_list not checked"
  echo "check_format: OK: $what formatted (clang-format $required_major)$skipped"
  exit 0
fi
problems=()
[ "$bad" = 0 ] || problems+=("$bad of $what not formatted")
[ ${#stale[@]} = 0 ] || problems+=("$(plural ${#stale[@]} "stale entry" | sed 's/entrys$/entries/') in $pending_list")
echo "check_format: FAILED: ${problems[0]}${problems[1]:+, ${problems[1]}}; tools/check_format.sh --fix${base:+ --changed $base}" \
     "formats the files it checks and removes stale entries"
exit 1
