#!/usr/bin/env bash
# gpu_bench.sh [BUILD_DIR] [FILTER]: the Vulkan backend on this machine's device against the CPU
# extractor, ready for a machine with a real GPU. Builds BUILD_DIR (default build: .ci/setup's
# Release tree) if isohull-bench-extract is missing, fetches the CT head when it is not cached
# (tests/data/fetch.sh), runs the benchmark's Vulkan cases (512^3 float sphere and gyroid, the
# 256^3 fields, the 64^4 sphere, the CT head, a batch of 16 isovalues of it, 6 fields one after
# the other, plainly and pipelined, staged and not) and the CPU's on the
# same fields, and prints a table: each pass's device time (upload, classify, scan, compact,
# generate; device timestamps, the upload's host copy by the host clock), the wall time with the
# upload and with the field resident (wall less upload), Gvox/s (grid vertices classified and
# scanned a second of device time) and, per field, the CPU's wall time. FILTER narrows the cases
# (a Google Benchmark regular expression; default all of the above).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${1:-$root/build}"
filter="${2:-^extract_vulkan/|^extract_batch/|^extract_sequence/|^extract/(sphere|gyroid|marschner_lobb|ct_head_bone|sphere4_64|moving_sphere4|sphere512|gyroid512)/}"
if [ ! -x "$build/isohull-bench-extract" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" --target isohull-bench-extract -j"$(nproc)"
fi
data="${ISOHULL_DATA:-$HOME/.cache/isohull-data}"
[ -f "$data/ct-head/ct_head.nhdr" ] || bash "$root/tests/data/fetch.sh" "$data" >/dev/null
out="$(mktemp "${TMPDIR:-/tmp}/gpu-bench.XXXXXX.json")"
ISOHULL_DATA="$data" "$build/isohull-bench-extract" --benchmark_filter="$filter" --benchmark_repetitions=3 \
  --benchmark_report_aggregates_only=true --benchmark_format=json >"$out"
/usr/bin/python3 - "$out" <<'PY'
import json, sys
report = json.load(open(sys.argv[1]))
rows = [b for b in report["benchmarks"] if b.get("aggregate_name") == "median"]
def ms(b):
    return b["real_time"] * {"ms": 1, "us": 1e-3, "ns": 1e-6, "s": 1e3}[b["time_unit"]]
print("host: %s, %d CPUs; %s" % (report["context"].get("host_name", "?"), report["context"].get("num_cpus", 0), report["context"].get("date", "")))
devices = {b.get("label", "") for b in rows if b["run_name"].startswith("extract_vulkan/")}
print("device:", ", ".join(sorted(d for d in devices if d)) or "?")
print()
print("%-28s %10s %8s %9s %8s %8s %9s %10s %10s %8s" % ("case (medians of 3)", "wall ms", "upload", "classify", "scan", "compact", "generate",
                                                         "resident", "simplices", "Gvox/s"))
for b in rows:
    name = b["run_name"] = b["run_name"].replace("/real_time", "")
    if name.startswith("extract_vulkan/"):
        wall = ms(b)
        print("%-28s %10.2f %8.2f %9.2f %8.2f %8.2f %9.2f %10.2f %10d %8.2f" % (name, wall, b["upload_ms"], b["classify_ms"], b["scan_ms"],
              b["compact_ms"], b["generate_ms"], wall - b["upload_ms"], b["simplices"], b["gvox_s"]))
print()
print("%-44s %10s %12s" % ("CPU, batches, sequences (medians of 3)", "wall ms", "simplices"))
for b in rows:
    name = b["run_name"]
    if name.startswith(("extract/", "extract_batch/", "extract_sequence/")):
        print("%-44s %10.2f %12d   %s" % (name, ms(b), b["simplices"], b.get("label", "")))
PY
echo "(the raw report: $out)"
