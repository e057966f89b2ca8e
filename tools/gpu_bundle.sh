#!/usr/bin/env bash
# Packs what a bare GPU machine lacks to run the built binaries: every shared library they load that
# is not glibc, the GL loaders (carried as .gl packages) or the NVIDIA driver, as .gpulibs/libs.tar.xz
# (xz: the device's carry limit is 64 MiB), the DejaVu font of the renderer's text, and the binaries
# (.gpubin/). Carry .gpulibs, .gpubin and .gl.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=${1:-$root/build/release/bin}
mkdir -p "$root/.gpulibs"
grep -qx '/.gpulibs/' "$root/.git/info/exclude" 2>/dev/null || echo '/.gpulibs/' >>"$root/.git/info/exclude"
for b in "$bin"/sandglass "$bin"/sandglass_tests "$bin"/sandglass_movie_bench; do if [ -x "$b" ]; then ldd "$b"; fi; done |
  awk '$3 ~ /^\// {print $3}' | sort -u |
  grep -vE '/(libc|libm|libpthread|libdl|librt)\.so|ld-linux|/libEGL|/libGL|/libOpenGL|/libGLX|/libGLdispatch|/libcuda\.so' \
  >"$root/.gpulibs/libs.txt"
tar -chf - -T "$root/.gpulibs/libs.txt" 2>/dev/null | xz -T0 -9e >"$root/.gpulibs/libs.tar.xz"
cp /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf "$root/.gpulibs/"
# The GL loader (glvnd's libEGL and libGLdispatch), which every binary links: gpu_check.sh uses this copy
# when no .gl packages were carried, so that the simulation, its tests and benchmarks load without them
# (rendering on the GPU still needs .gl).
mkdir -p "$root/.gpulibs/egl"
cp -L /lib/x86_64-linux-gnu/libEGL.so.1 /lib/x86_64-linux-gnu/libGLdispatch.so.0 "$root/.gpulibs/egl/"
rm -rf "$bin/lib"
# The binaries themselves, stripped and xz-compressed into .gpubin/ (the carry limit leaves no room for
# build/release/bin as it is); gpu_check.sh unpacks them into build/release/bin.
mkdir -p "$root/.gpubin"
grep -qx '/.gpubin/' "$root/.git/info/exclude" 2>/dev/null || echo '/.gpubin/' >>"$root/.git/info/exclude"
for b in "$bin"/sandglass "$bin"/sandglass_tests "$bin"/sandglass_movie_bench; do
  if [ -x "$b" ]; then strip -o "/tmp/$(basename "$b").stripped" "$b" && xz -9 -T0 -c "/tmp/$(basename "$b").stripped" >"$root/.gpubin/$(basename "$b").xz"; fi
done
du -sh "$root/.gpulibs" "$root/.gpubin"
