#!/usr/bin/env bash
# check.sh SOURCE_DIR BUILD_DIR WORK_DIR MODE: builds and runs the consumer project against isohull
# as another project would take it. MODE: installed (cmake --install BUILD_DIR into WORK_DIR,
# then find_package), installed-vulkan (the same, also with isohull::vulkan), subdirectory
# (add_subdirectory of SOURCE_DIR, CPU-only).
set -euo pipefail
src=$1 build=$2 work=$3 mode=$4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
case $mode in
  installed|installed-vulkan)
    cmake --install "$build" --prefix "$work/prefix" >/dev/null
    vulkan=OFF
    [ "$mode" = installed-vulkan ] && vulkan=ON
    cmake "${generator[@]}" -S "$here" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" -DCONSUMER_VULKAN=$vulkan >/dev/null
    ;;
  subdirectory)
    # CPU-only: the library built with nothing but a compiler, CMake and GMP among its needs.
    cmake "${generator[@]}" -S "$here" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DISOHULL_SOURCE_DIR="$src" >/dev/null
    ;;
  *) echo "check.sh: unknown mode '$mode'" >&2; exit 2 ;;
esac
cmake --build "$work/build" -j"$(nproc)" >/dev/null
"$work/build/consumer"
