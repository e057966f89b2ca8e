#!/usr/bin/env bash
# Copies the shared libraries of the built binaries that a bare GPU machine lacks (toml++, OpenMP,
# and a matching libstdc++) into BUILD_DIR/bin/lib, so that carrying BUILD_DIR/bin is enough there.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build/release}
mkdir -p "$build/bin/lib"
for bin in "$build"/bin/sandglass "$build"/bin/sandglass_tests; do
  ldd "$bin" | awk '$3 ~ /^\// {print $3}' | grep -E 'tomlplusplus|gomp|stdc\+\+|gcc_s' | while read -r lib; do
    cp -L "$lib" "$build/bin/lib/"
  done
done
du -sh "$build/bin"
