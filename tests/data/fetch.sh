#!/usr/bin/env bash
# Real volumes made outside this project, taken from Debian packages, for trying isohull on
# data it was not written against. See tests/data/README.md for what each file is.
#
#   tests/data/fetch.sh [DIR]
#
# DIR defaults to $ISOHULL_DATA, else ${XDG_CACHE_HOME:-$HOME/.cache}/isohull-data. The data
# folder is the last line on stdout (d=$(tests/data/fetch.sh | tail -n 1)); progress and
# errors go to stderr. A file already there that passes its check is kept, so a second run
# downloads nothing. Needs apt-get (any Debian or Ubuntu), dpkg-deb, tar and gzip; root is
# not needed and nothing is installed: the packages are unpacked into a scratch folder.
set -euo pipefail
shopt -s inherit_errexit  # a failure inside $(...) stops the script too

me=${0##*/}
die() { echo "$me: $*" >&2; exit 1; }
say() { echo "$me: $*" >&2; }

data=${1:-${ISOHULL_DATA:-${XDG_CACHE_HOME:-$HOME/.cache}/isohull-data}}
for tool in apt-get apt-cache dpkg-deb tar gzip; do
  command -v "$tool" >/dev/null || die "needs $tool (the packages come from Debian's archive)"
done
mkdir -p "$data/ct-head" "$data/climate" || die "cannot create $data"
data=$(cd "$data" && pwd)

# Scratch space inside the data folder, so finished files are renamed into place (never
# left half-written by an interrupted run) without crossing filesystems.
scratch=$(mktemp -d "$data/.fetch.XXXXXX")
trap 'rm -rf "$scratch"' EXIT

ct_bytes=$((256 * 256 * 108 * 2))  # 256x256x108 int16

# The checks: a file counts as there only if it passes its own.
ct_raw_ok() { [ -f "$1" ] && [ "$(stat -c %s "$1")" -eq "$ct_bytes" ]; }
ct_gzip_ok() { [ -f "$1" ] && [ "$(gzip -dc "$1" 2>/dev/null | wc -c)" -eq "$ct_bytes" ]; }
# NetCDF classic (CDF\1) or 64-bit offset (CDF\2), holding the variable it is fetched for.
netcdf_ok() {
  [ -f "$1" ] || return 1
  local magic
  magic=$(head -c 4 "$1" | od -An -c | tr -d ' ')
  [ "$magic" = 'CDF001' ] || [ "$magic" = 'CDF002' ] || return 1
  head -c 65536 "$1" | grep -aq "$2"
}

# Unpacks Debian package $1 into $scratch/$1 (once per run), telling a missing package from a
# failed download.
unpacked() {
  local pkg=$1 dir=$scratch/$1
  if [ ! -d "$dir" ]; then
    say "downloading Debian package $pkg"
    if ! apt-cache show "$pkg" >/dev/null 2>&1; then
      die "package $pkg is not in apt's package lists (run 'apt-get update' first; it is in Debian's main archive)"
    fi
    if ! (cd "$scratch" && apt-get download "$pkg" >"$scratch/apt-$pkg.log" 2>&1); then
      sed 's/^/  /' "$scratch/apt-$pkg.log" >&2
      die "apt-get download $pkg failed (no network, or stale package lists: try 'apt-get update')"
    fi
    local deb
    deb=$(find "$scratch" -maxdepth 1 -name "${pkg}_*.deb" | head -n 1)
    [ -n "$deb" ] || die "apt-get download $pkg left no .deb"
    dpkg-deb -x "$deb" "$dir" || die "cannot unpack $deb"
  fi
  echo "$dir"
}

# The one file called $2 inside package $1's files.
file_in() {
  local dir found
  dir=$(unpacked "$1")
  found=$(find "$dir" -name "$2" -type f | head -n 1)
  [ -n "$found" ] || die "package $1 has no $2 (a new version with other contents?)"
  echo "$found"
}

# The CT head: InVesalius's example project Cranium.inv3 is a gzipped tar whose matrix.dat
# is the raw volume (int16, x fastest) with no header; the sizes and spacing below are the
# ones in its own project file.
ct=$data/ct-head
if ! ct_raw_ok "$ct/ct_head.raw"; then
  project=$(file_in invesalius-examples Cranium.inv3)
  mkdir "$scratch/cranium"
  tar -xzf "$project" -C "$scratch/cranium" || die "cannot unpack $project"
  matrix=$(find "$scratch/cranium" -name matrix.dat -type f | head -n 1)
  [ -n "$matrix" ] || die "Cranium.inv3 holds no matrix.dat"
  ct_raw_ok "$matrix" || die "matrix.dat in Cranium.inv3 has $(stat -c %s "$matrix") bytes, expected $ct_bytes"
  chmod 644 "$matrix"  # the tar has it world-writable
  mv "$matrix" "$ct/ct_head.raw"
fi
if ! ct_gzip_ok "$ct/ct_head.raw.gz"; then
  say "compressing ct_head.raw for the gzip variant"
  gzip -6 -n -c "$ct/ct_head.raw" >"$scratch/ct_head.raw.gz"
  mv "$scratch/ct_head.raw.gz" "$ct/ct_head.raw.gz"
fi
# The headers are rewritten when they differ from these, so a changed script takes effect.
header() {  # header FILE ENCODING DATAFILE
  cat >"$scratch/header" <<EOF
NRRD0004
# CT of a human head, Hounsfield units; from Debian's invesalius-examples (Cranium.inv3)
type: int16
dimension: 3
sizes: 256 256 108
spacings: 0.9570312 0.9570312 1.5
endian: little
encoding: $2
data file: $3
EOF
  cmp -s "$scratch/header" "$ct/$1" || mv "$scratch/header" "$ct/$1"
}
header ct_head.nhdr raw ct_head.raw
header ct_head_gzip.nhdr gzip ct_head.raw.gz

# The climate fields: netCDF files shipped with the Ferret analysis tool's data sets.
for pair in ocean_atlas_subset.nc:TEMP coads_climatology.cdf:SST; do
  name=${pair%%:*} variable=${pair#*:}
  netcdf_ok "$data/climate/$name" "$variable" && continue
  src=$(file_in ferret-datasets "$name")
  netcdf_ok "$src" "$variable" || die "$name in ferret-datasets is not a netCDF file with $variable"
  cp "$src" "$scratch/$name" && mv "$scratch/$name" "$data/climate/$name"
done

say "all files present and checked"
echo "$data"
