#!/usr/bin/env bash
# slice_errors.sh ISOHULL WORKDIR: bad planes, times and inputs for `isohull slice` give one line
# on stderr naming the problem, a non-zero exit, and no output file.
set -u
isohull=$1 dir=$2
mkdir -p "$dir"
"$isohull" extract --expr "x^2+y^2+z^2+t^2" --dims 9,9,9,7 --iso 0.5 --quiet --out "$dir/s.ihmesh" || exit 1
head -c 300 "$dir/s.ihmesh" >"$dir/short.ihmesh"
"$isohull" extract --expr "x^2+y^2+z^2" --dims 9,9,9 --iso 0.5 --quiet --out "$dir/s.off" || exit 1
status=0
check() {  # PATTERN ARGS...: slicing with ARGS fails with PATTERN, one line, nothing written
  local pattern=$1
  shift
  rm -f "$dir/out.off"
  err=$("$isohull" slice "$@" --out "$dir/out.off" 2>&1 >/dev/null)
  rc=$?
  if [ $rc -eq 0 ] || ! grep -Eq -- "$pattern" <<<"$err" || [ "$(wc -l <<<"$err")" -ne 1 ] || [ -e "$dir/out.off" ]; then
    echo "FAIL ($*): exit $rc, stderr: $err"
    status=1
  fi
}
check "normal is zero" "$dir/s.ihmesh" --hyperplane 0,0,0,0:1
check "has 3 normal components; the mesh is 4D" "$dir/s.ihmesh" --hyperplane 1,0,0:1
check "not a number" "$dir/s.ihmesh" --hyperplane 1,0,x,0:1
check "time 1.5 is outside the data \(-1 to 1\)" "$dir/s.ihmesh" --t 1.5
check "time -2 is outside the data" "$dir/s.ihmesh" --t -2
check "--axis 4 out of range for a 4D mesh" "$dir/s.ihmesh" --axis 4 --at 0
check "--axis -1 out of range" "$dir/s.ihmesh" --axis -1 --at 0
check "--axis and --at go together" "$dir/s.ihmesh" --axis 1
check "give one plane" "$dir/s.ihmesh" --t 0 --axis 0 --at 0
check "give one plane" "$dir/s.ihmesh"
check "missing.ihmesh: cannot open" "$dir/missing.ihmesh" --t 0
check "short.ihmesh: the header's .* need another file size" "$dir/short.ihmesh" --t 0
check "s.off: not an isohull mesh file" "$dir/s.off" --t 0
[ $status -eq 0 ] && echo "all refused"
exit $status
