#!/usr/bin/env bash
# Runs every fuzz target of BUILD_DIR (a build with -DISOHULL_BUILD_FUZZERS=ON) for SECONDS
# each, two at a time, from its seed corpus in corpus/<target>/ (copied: the seeds stay as they
# are), and fails if any target finds a crash, a sanitizer report, a leak, a timeout or an
# out-of-memory input; its reproducer is left in the work folder, which is printed.
# Usage: tests/fuzz/run.sh BUILD_DIR SECONDS [TARGET...]
# Environment: FUZZ_WORK (the work folder: corpora, logs, crash files; default a new temporary
# folder), FUZZ_JOBS (targets at a time, default 2), FUZZ_FLAGS (more libFuzzer flags),
# FUZZ_RUNS (N: a fixed seed and N inputs a target after its corpus instead of SECONDS, so that
# a run is the same run on any machine: what CI does), FUZZ_WORKERS (K processes a target, seeds
# 1 to K, over one corpus folder that each reloads to take up the others' finds; FUZZ_RUNS is
# then split among them: how a long run uses more cores than one; default 1).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
[ $# -ge 2 ] || { echo "usage: $0 BUILD_DIR SECONDS [TARGET...]" >&2; exit 2; }
build="$(cd "$1" && pwd)"; seconds="$2"; shift 2
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(nrrd npy table expression netcdf polytope)
work="${FUZZ_WORK:-$(mktemp -d "${TMPDIR:-/tmp}/isohull-fuzz.XXXXXX")}"
# ASan keeps every distinct allocation stack it records (30 frames by default) for the life of
# the process; the expression front end's recursion makes new ones without end, about 0.4 KB an
# input, so a long run would reach -rss_limit_mb below on ASan's bookkeeping alone (none of it
# is isohull's: with malloc_context_size=0 the process stays at 61 MB). Eight frames bound it.
export ASAN_OPTIONS="${ASAN_OPTIONS:-malloc_context_size=8}"
jobs="${FUZZ_JOBS:-2}"
mkdir -p "$work"

run_one() {
  local t="$1" bin="$build/fuzz/fuzz_$1" dir="$work/$1"
  [ -x "$bin" ] || { echo "fuzz $t: no $bin (configure with -DISOHULL_BUILD_FUZZERS=ON and build the fuzzers target)" >&2; return 1; }
  mkdir -p "$dir/corpus" "$dir/artifacts"
  local dict=()
  [ -f "$here/$t.dict" ] && dict=(-dict="$here/$t.dict")
  local workers="${FUZZ_WORKERS:-1}" k pids=() failed=0 logs=()
  for ((k = 1; k <= workers; ++k)); do
    # -timeout: one input may take 10 s (an ASan build); -rss_limit_mb: also the malloc limit, so
    # a reader allocating what a tiny input claims fails here.
    local budget=(-max_total_time="$seconds")
    [ -n "${FUZZ_RUNS:-}" ] && budget=(-seed="$k" -runs="$(( (FUZZ_RUNS + workers - k) / workers ))")
    local log="$dir/log"
    [ "$workers" -gt 1 ] && log="$dir/log.$k"
    logs+=("$log")
    "$bin" "$dir/corpus" "$here/corpus/$t" "${dict[@]}" "${budget[@]}" -timeout=10 -rss_limit_mb=2048 \
      -max_len=8192 -print_final_stats=1 -artifact_prefix="$dir/artifacts/" ${FUZZ_FLAGS:-} >"$log" 2>&1 &
    pids+=($!)
  done
  for k in "${!pids[@]}"; do
    wait "${pids[$k]}" && continue
    failed=1
    echo "fuzz $t: FAILED (log ${logs[$k]}, reproducer in $dir/artifacts/):" >&2
    grep -E 'ERROR|SUMMARY|==[0-9]+==|runtime error|Test unit written' "${logs[$k]}" | head -20 >&2 || tail -30 "${logs[$k]}" >&2
  done
  [ $failed = 0 ] || return 1
  local done_lines
  done_lines="$(for log in "${logs[@]}"; do grep -o 'Done [0-9]* runs in [0-9]* second(s)' "$log" | tail -1; done | paste -sd ';' | sed 's/;/; /g')"
  echo "fuzz $t: $done_lines, $(ls "$dir/corpus" | wc -l) inputs in the corpus"
}

status=0
pids=()
names=()
for t in "${targets[@]}"; do
  run_one "$t" & pids+=($!); names+=("$t")
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}"); names=("${names[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
echo "fuzz: work folder $work"
exit $status
