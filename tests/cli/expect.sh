#!/usr/bin/env bash
# expect.sh RC PATTERN [--one-line] -- COMMAND...
# Runs COMMAND; passes when it exits with RC and its output (stdout + stderr) matches the
# extended regular expression PATTERN; with --one-line, stderr must be exactly one line.
set -u
rc_want=$1 pattern=$2
shift 2
one_line=0
[ "${1:-}" = "--one-line" ] && { one_line=1; shift; }
[ "${1:-}" = "--" ] && shift
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
"$@" >"$out" 2>"$err"
rc=$?
status=0
if [ "$rc" -ne "$rc_want" ]; then echo "exit code $rc, expected $rc_want"; status=1; fi
if ! cat "$out" "$err" | grep -Eq -- "$pattern"; then echo "output does not match: $pattern"; status=1; fi
if [ "$one_line" -eq 1 ] && [ "$(wc -l <"$err")" -ne 1 ]; then echo "stderr is not one line"; status=1; fi
if [ "$status" -ne 0 ]; then echo "--- stdout"; head -c 2000 "$out"; echo "--- stderr"; head -c 2000 "$err"; fi
exit $status
