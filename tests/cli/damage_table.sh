#!/usr/bin/env bash
# damage_table.sh ISOHULL WORKDIR EXPECT: truncated, wrong-version and corrupted table files
# are refused with one line naming the file, and no output file is written.
set -u
isohull=$1 dir=$2 expect=$3
mkdir -p "$dir"
cd "$dir" || exit 1
"$isohull" table cube 3 --out good.ihtb || exit 1
size=$(stat -c %s good.ihtb)
head -c $((size - 7)) good.ihtb > truncated.ihtb
head -c 30 good.ihtb > header-only.ihtb
cp good.ihtb version.ihtb && printf '\x09' | dd of=version.ihtb bs=1 seek=8 conv=notrunc status=none
cp good.ihtb corrupt.ihtb && printf '\xff' | dd of=corrupt.ihtb bs=1 seek=$((size - 20)) conv=notrunc status=none
: > empty.ihtb
fail=0
"$expect" 1 "truncated.ihtb: truncated table" --one-line -- "$isohull" table-info truncated.ihtb --json t.json || fail=1
"$expect" 1 "header-only.ihtb: truncated table" --one-line -- "$isohull" table-info header-only.ihtb || fail=1
"$expect" 1 "version.ihtb: unsupported table version 9" --one-line -- "$isohull" table-info version.ihtb || fail=1
"$expect" 1 "corrupt.ihtb: checksum mismatch" --one-line -- "$isohull" table-info corrupt.ihtb --json c.json || fail=1
"$expect" 1 "empty.ihtb: truncated table" --one-line -- "$isohull" table-info empty.ihtb || fail=1
if ls ./*.json >/dev/null 2>&1; then echo "a JSON file was written for a bad table"; fail=1; fi
exit $fail
