#!/usr/bin/env bash
# memory_budget.sh ISOHULL WORKDIR EXPECT: a run that does not fit the memory budget is refused
# before it allocates, with a one-line error that says what needs how much and what there is,
# and nothing is written; --max-memory sets the budget, and bad sizes are refused.
set -u
isohull=$1 work=$2 expect=$3
rm -rf "$work" && mkdir -p "$work/out"
fail=0
check() {  # check NAME RC PATTERN COMMAND...
  local name=$1 rc=$2 pattern=$3
  shift 3
  if ! "$expect" "$rc" "$pattern" --one-line -- "$@"; then echo "FAILED: $name"; fail=1; fi
  if [ -n "$(ls -A "$work/out")" ]; then echo "FAILED: $name left $(ls -A "$work/out" | tr '\n' ' ')"; fail=1; rm -rf "$work/out"/*; fi
}
out=$work/out
# The input: 400 x 400 x 100 floats are 61 MiB (the budget counts the process's own 15 MiB).
check expr_over_budget 1 "^isohull: error: --expr's samples needs 61 MiB of memory, and [0-9.]+ MiB is available \(a budget of 40 MiB, [0-9.]+ MiB of it in use\); --max-memory sets another budget$" \
  "$isohull" extract --expr x --dims 400,400,100 --iso 0 --out "$out/x.ply" --max-memory 40M
# Before the command's name too.
check expr_budget_first 1 "needs 61 MiB of memory, and [0-9.]+ MiB is available \(a budget of 50 MiB" \
  "$isohull" --max-memory 50M extract --expr x --dims 400,400,100 --iso 0 --out "$out/x.ply"
# The same run within a budget that holds it.
"$isohull" extract --expr 'x^2+y^2+z^2' --dims 40,40,10 --iso 0.5 --out "$work/fits.ply" --max-memory 64M --quiet || { echo "FAILED: fits"; fail=1; }
# The output: an 8 MiB input whose surface (1,228,800 vertices, 23 MiB) needs more than the
# budget leaves after it (the process itself is about 15 MiB).
check mesh_over_budget 1 "^isohull: error: the isosurface's 1228800 vertices needs 23 MiB of memory, and" \
  "$isohull" extract --expr 'sin(40*x)*sin(40*y)*sin(40*z)' --dims 128,128,128 --iso 0.01 --out "$out/m.ply" --max-memory 40M
# The address-space limit (ulimit -v) is seen without --max-memory.
check ulimit 1 "--expr's samples needs 1.5 GiB of memory, and [0-9.]+ [MG]iB is available \(ulimit -v\)" \
  bash -c "ulimit -v 1000000 && exec \"$isohull\" extract --expr x --dims 1000,1000,400 --iso 0 --out \"$out/u.ply\""
# An interval volume over budget, after its input (31 MiB, in use beside the program's own
# 20-odd MiB: its shared libraries, MPI's and GLFW's among them). Its lifted field is not
# stored (the CPU reads f for every level), so the first step past the budget is the mesh's
# (15 MiB, with 64 MiB in use by then).
check interval_over_budget 1 "the isosurface's [0-9]+ vertices needs [0-9]+ MiB of memory, and [0-9.]+ [a-zA-Z]+ is available \(a budget of 72 MiB, [0-9.]+ MiB of it in use" \
  "$isohull" interval --expr 'x^2+y^2+z^2' --dims 200,200,200 --levels 0.1,0.2,0.3 --out "$out/i.vtu" --max-memory 72M
# --sample with --json keeps an index of the labelings written, bounded by the distinct ones.
check sample_index 1 "^isohull: error: --json's index of 4294967296 labelings needs 384 GiB of memory" \
  "$isohull" table cube 7 --sample 4294967296 --json "$out/s.json"
"$isohull" table cube 3 --sample 100000 --json "$work/s.json" --max-memory 30M --quiet || { echo "FAILED: a cube 3 sample's index is 256 labelings"; fail=1; }
# Sizes.
check bad_unit 2 "^isohull: error: --max-memory: '8Q': unknown unit" "$isohull" extract --expr x --dims 4 --iso 0 --max-memory 8Q
check zero 2 "^isohull: error: --max-memory: '0' is not a size" "$isohull" extract --expr x --dims 4 --iso 0 --max-memory 0
check negative 2 "is not a size" "$isohull" extract --expr x --dims 4 --iso 0 --max-memory -1G
check words 2 "is not a size" "$isohull" extract --expr x --dims 4 --iso 0 --max-memory "1 G B"
exit $fail
