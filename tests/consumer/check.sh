#!/usr/bin/env bash
# check.sh SOURCE_DIR BUILD_DIR WORK_DIR MODE: builds and runs the consumer project against isohull
# as another project would take it. MODE: installed (cmake --install BUILD_DIR into WORK_DIR,
# then find_package), installed-vulkan (the same, also with isohull::vulkan), installed-mpi
# (the same, also with isohull::mpi: consumer_mpi under mpirun -n 3), subdirectory
# (add_subdirectory of SOURCE_DIR, CPU-only).
set -euo pipefail
src=$1 build=$2 work=$3 mode=$4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
case $mode in
  installed|installed-vulkan|installed-mpi)
    cmake --install "$build" --prefix "$work/prefix" >/dev/null
    vulkan=OFF mpi=OFF
    [ "$mode" = installed-vulkan ] && vulkan=ON
    [ "$mode" = installed-mpi ] && mpi=ON
    cmake "${generator[@]}" -S "$here" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" -DCONSUMER_VULKAN=$vulkan \
      -DCONSUMER_MPI=$mpi >/dev/null
    ;;
  subdirectory)
    # CPU-only: the library built with nothing but a compiler, CMake and GMP among its needs.
    cmake "${generator[@]}" -S "$here" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DISOHULL_SOURCE_DIR="$src" >/dev/null
    ;;
  *) echo "check.sh: unknown mode '$mode'" >&2; exit 2 ;;
esac
cmake --build "$work/build" -j"$(nproc)" >/dev/null
"$work/build/consumer"
if [ "$mode" = installed-mpi ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # CI runs as root
  mpirun --oversubscribe -n 3 "$work/build/consumer_mpi" "$work/sphere"
fi
