#!/usr/bin/env bash
# signals.sh ISOHULL WORKDIR: a run ended by SIGINT, SIGTERM or SIGHUP while it writes leaves
# nothing in the output folder (no temporary, no part of a multi-file output, no --frames
# staging folder) and ends by the signal (exit status 128 + its number); a target name as long
# as the file system allows is written (the temporaries' names do not grow with it). The
# signal arrives at a chosen write system call, injected by strace (deterministic, unlike a
# timed kill); without a working strace the test is skipped (exit 77).
set -eu
isohull=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir/out"
if ! strace -f -o /dev/null -e trace=none true 2>/dev/null; then
  echo "strace cannot trace here: skipped"
  exit 77
fi
interrupted() {  # interrupted SIGNAL CALL WHEN ARGS...: ARGS ended by SIGNAL at the WHENth CALL
  local sig=$1 call=$2 when=$3 rc=0 want
  shift 3
  strace -f -o /dev/null -e trace="$call" -e inject="$call":signal="$sig":when="$when" "$isohull" "$@" --quiet || rc=$?
  want=$((128 + $(kill -l "$sig")))
  [ "$rc" = "$want" ] || { echo "$sig at $call $when: exit status $rc, expected $want: $*" >&2; exit 1; }
  if [ -n "$(ls -A "$dir/out")" ]; then
    echo "$sig at $call $when left files behind: $*" >&2
    ls -lA "$dir/out" >&2
    exit 1
  fi
}
sphere=(--expr "x^2+y^2+z^2" --dims 60,60,60 --iso 0.5)
# .ply: between its header and vertices and its faces (the second writev of the temporary).
interrupted INT writev 2 extract "${sphere[@]}" --out "$dir/out/s.ply"
interrupted TERM writev 2 extract "${sphere[@]}" --out "$dir/out/s.ply"
interrupted HUP writev 2 extract "${sphere[@]}" --out "$dir/out/s.ply"
# .npy: two files, the signal while the second is written (the first is written already).
interrupted TERM writev 2 extract "${sphere[@]}" --out "$dir/out/s.npy"
# An interval volume's .vtu, and a table.
interrupted INT writev 2 interval --expr "x^2+y^2+z^2" --dims 30,30,30 --range 0.3:0.5 --out "$dir/out/band.vtu"
interrupted INT writev 1 table cube 4 --out "$dir/out/cube4.ihtb"
# --frames: frames written to a staging folder beside the targets, the signal in the fourth
# frame's write; the folder and the frames staged in it go.
interrupted INT writev 12 extract --expr "(x-0.5*t)^2+y^2+z^2" --dims 20,20,20,9 --iso 0.2 --frames 6 --out "$dir/out/f_%d.vtu"
# For comparison, the same runs uninterrupted write their files.
"$isohull" extract --expr "(x-0.5*t)^2+y^2+z^2" --dims 20,20,20,9 --iso 0.2 --frames 6 --quiet --out "$dir/out/f_%d.vtu"
[ "$(ls -A "$dir/out" | wc -l)" = 7 ]
rm -f "$dir/out"/*
# The longest name ext4 and most file systems take (255 bytes), and one past it.
long=$(printf 'a%.0s' $(seq 251))
"$isohull" extract "${sphere[@]}" --quiet --out "$dir/out/$long.ply"
[ -s "$dir/out/$long.ply" ]
[ "$(ls -A "$dir/out" | wc -l)" = 1 ]
rm -f "$dir/out"/*
if "$isohull" extract "${sphere[@]}" --quiet --out "$dir/out/a$long.ply" 2>"$dir/err"; then echo "a 256-byte name was accepted" >&2; exit 1; fi
grep -q "File name too long" "$dir/err"
[ -z "$(ls -A "$dir/out")" ]
echo "signals: nothing left behind; a 255-byte name written"
