#!/usr/bin/env bash
# ctest CheckFormat.Script: tools/check_format.sh in a throw-away git repository (the script and
# .clang-format copied from SOURCE_DIR) with a clean file, a file made badly formatted and a pending one.
#   test_check_format.sh SOURCE_DIR SCRATCH_DIR
# Exits 77 (ctest: skipped) when clang-format 14 or git is missing.
set -uo pipefail

src=${1:?usage: test_check_format.sh SOURCE_DIR SCRATCH_DIR}
scratch=${2:?usage: test_check_format.sh SOURCE_DIR SCRATCH_DIR}

# The same search as tools/check_format.sh: $CLANG_FORMAT if set, else clang-format-14, else clang-format.
have_clang_format_14() {
  local c candidates=(clang-format-14 clang-format)
  [ -z "${CLANG_FORMAT:-}" ] || candidates=("$CLANG_FORMAT")
  for c in "${candidates[@]}"; do
    if command -v "$c" >/dev/null; then
      "$c" --version 2>/dev/null | grep -q 'clang-format version 14\.'
      return
    fi
  done
  return 1
}
if ! have_clang_format_14; then
  echo "SKIP: no clang-format 14 (\$CLANG_FORMAT, else clang-format-14 or clang-format on PATH; Debian 12: apt-get install clang-format, which tools/bootstrap.sh does)"
  exit 77
fi
command -v git >/dev/null || { echo "SKIP: git not found"; exit 77; }

mkdir -p "$scratch"
work=$(mktemp -d "$scratch/check_format.XXXXXX")
trap 'rm -rf "$work"' EXIT
repo=$work/repo
mkdir -p "$repo/tools" "$repo/src"
cp "$src/tools/check_format.sh" "$repo/tools/"
cp "$src/.clang-format" "$repo/"

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
out=""
rc=0
# run ARGS...: runs the script in the scratch repository, keeps its output and status.
run() {
  rc=0
  out=$(cd "$repo" && bash tools/check_format.sh "$@" 2>&1) || rc=$?
  printf '$ tools/check_format.sh %s   -> %d\n%s\n' "$*" "$rc" "$out" | sed 's/^/  /'
}
expect_rc() { [ "$rc" = "$1" ] || fail "$2: exit status $rc, expected $1"; }
expect_out() { grep -qF -- "$1" <<<"$out" || fail "$2: the output does not contain '$1'"; }
expect_no_out() { ! grep -qF -- "$1" <<<"$out" || fail "$2: the output contains '$1'"; }

clean_text='// A file as clang-format 14 lays it out.
#include <cstdio>

namespace demo {

int clean_function(int x) { return x + 1; }

}  // namespace demo
'
bad_text='// A file as clang-format 14 would not lay it out.
int  bad_function( int x ){return x+1;}
'
printf '%s' "$clean_text" > "$repo/src/clean.cpp"
printf '%s' "$clean_text" | sed 's/clean_function/other_function/' > "$repo/src/other.cpp"
printf '%s' "$bad_text" > "$repo/src/legacy.cpp"
printf '%s' "$bad_text" > "$repo/src/gone.cpp"
printf '# not formatted yet\nsrc/legacy.cpp\nsrc/gone.cpp\n' > "$repo/tools/format_pending.txt"
git -C "$repo" init -q
git -C "$repo" add -A
git -C "$repo" -c user.name=test -c user.email=test@example.invalid commit -q -m base || { echo "FAIL: git commit"; exit 1; }
# A branch that moved on from the base: it changed the pending src/legacy.cpp (still not formatted).
git -C "$repo" checkout -q -b moved
printf '// changed upstream\n' >> "$repo/src/legacy.cpp"
git -C "$repo" -c user.name=test -c user.email=test@example.invalid commit -q -a -m upstream || { echo "FAIL: git commit"; exit 1; }
git -C "$repo" checkout -q -

echo "-- full check of the committed tree (legacy.cpp and gone.cpp pending)"
run
expect_rc 0 "full check, clean tree"
expect_out "OK: 2 files formatted" "full check, clean tree"
expect_out "2 files in tools/format_pending.txt not checked" "full check, clean tree"

echo "-- a changed file made badly formatted"
printf '%s' "$clean_text" | sed 's/int clean_function(int x) { return x + 1; }/int  clean_function( int x ){return x+1;}/' \
  > "$repo/src/clean.cpp"
sum_before=$(cksum < "$repo/src/clean.cpp")
run --changed HEAD
expect_rc 1 "--changed with a bad file"
expect_out "src/clean.cpp: not formatted" "--changed with a bad file"
expect_out "+int clean_function(int x) { return x + 1; }" "--changed with a bad file (diff head)"
expect_no_out "src/other.cpp" "--changed with a bad file (an unchanged file named)"
[ "$(cksum < "$repo/src/clean.cpp")" = "$sum_before" ] || fail "the check without --fix modified src/clean.cpp"

echo "-- --fix formats it"
run --fix --changed HEAD
expect_rc 0 "--fix --changed"
expect_out "formatted src/clean.cpp" "--fix --changed"
git -C "$repo" diff --quiet -- src/clean.cpp || fail "--fix did not give src/clean.cpp its clean layout back"

echo "-- only a clean change, against a branch that moved on (counted from the merge base)"
printf '\nint another_function() { return 2; }\n' >> "$repo/src/other.cpp"
run --changed moved
expect_rc 0 "--changed with only a clean file changed"
expect_out "OK: 1 changed file (since moved, from their merge base" "--changed with only a clean file changed"
git -C "$repo" checkout -q -- src/other.cpp

echo "-- a deleted file, an untracked bad one, a pending file formatted"
rm "$repo/src/clean.cpp"
printf '%s' "$bad_text" > "$repo/src/new.cpp"
printf '%s' "$clean_text" | sed 's/clean_function/legacy_function/' > "$repo/src/legacy.cpp"
run --changed HEAD
expect_rc 1 "--changed with a deleted, an untracked bad and a formatted pending file"
expect_out "src/new.cpp: not formatted" "--changed with an untracked bad file"
expect_no_out "src/clean.cpp" "--changed with a deleted file"
expect_out "tools/format_pending.txt:2: src/legacy.cpp is formatted: remove it from tools/format_pending.txt" \
  "--changed with a formatted pending file"
rm "$repo/src/new.cpp"
git -C "$repo" checkout -q -- src/clean.cpp

echo "-- stale pending entries: a file formatted, a file that no longer exists"
rm "$repo/src/gone.cpp"
run
expect_rc 1 "full check with stale pending entries"
expect_out "tools/format_pending.txt:2: src/legacy.cpp is already formatted: remove it from tools/format_pending.txt" \
  "full check, pending file formatted"
expect_out "tools/format_pending.txt:3: src/gone.cpp no longer exists: remove it from tools/format_pending.txt" \
  "full check, pending file deleted"
run --fix
expect_rc 0 "--fix with stale entries"
expect_out "removed src/gone.cpp from tools/format_pending.txt" "--fix with stale entries"
grep -qE 'src/(legacy|gone)\.cpp' "$repo/tools/format_pending.txt" && fail "--fix left a stale entry in the list"
grep -q '^# not formatted yet' "$repo/tools/format_pending.txt" || fail "--fix dropped the list's comment"

echo "-- another major version of clang-format is refused"
printf '#!/bin/sh\necho "clang-format version 17.0.6"\n' > "$work/clang-format-17"
chmod +x "$work/clang-format-17"
CLANG_FORMAT=$work/clang-format-17 run
expect_rc 2 "clang-format 17"
expect_out "pinned to clang-format 14" "clang-format 17"
CLANG_FORMAT=$work/no-such-clang-format run
expect_rc 2 "missing clang-format"

if [ $failures -gt 0 ]; then
  echo "$failures checks failed"
  exit 1
fi
echo "all checks passed"
