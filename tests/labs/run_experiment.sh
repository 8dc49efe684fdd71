#!/usr/bin/env bash
# The experiment lab (lab 2) as a student does it, with the installed Vantage: the checker must
# fail before the sweep ran and with the starter's empty answers, each with its hint, then pass
# once the instructors' solution (tests/labs/lab2/answer.py, reading the runs independently of
# the checker) has filled answers.yaml from the student's own sweep; then the same for the
# Python variant (lab2.py, starter and solution).
#   run_experiment.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build_dir="$1"; source_dir="$2"
work="$(mktemp -d /tmp/vantage-lab2.XXXXXX)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
vantage="$work/prefix/bin/vantage"
cp -r "$work/prefix/share/vantage/labs/lab2-gaussian-vs-entropy" "$work/lab"
cd "$work/lab"

expect_fail() {  # text
  set +e
  "$vantage" --log-level warn lab check 2 >"$work/out.txt" 2>&1
  local rc=$?
  set -e
  cat "$work/out.txt"
  [ "$rc" -eq 1 ] || { echo "the check exited $rc, expected 1"; exit 1; }
  grep -qF -- "$1" "$work/out.txt" || { echo "the report lacks: $1"; exit 1; }
}
expect_fail "Hint: in the lab folder, vantage sweep lab2_sweep.yaml --out results/lab2"
"$vantage" --log-level warn sweep lab2_sweep.yaml --out results/lab2 --jobs 2 --quiet
expect_fail "Hint: vantage report results/lab2 --html"
"$vantage" --log-level warn report results/lab2 --html >/dev/null
expect_fail "not answered (a number)"
python3 "$source_dir/tests/labs/lab2/answer.py" .
"$vantage" --log-level warn lab check 2 | tee "$work/out.txt"
grep -q "checks passed: well done" "$work/out.txt"
echo "lab 2: the checker fails before the sweep, before the report and on empty answers, and passes the solution"

# The Python variant (lab2.py, `import vantage` from the installed prefix), in the same folder:
# its sweep is the one above (resumed: nothing runs again). The starter leaves the answers empty.
pkg="$(ls -d "$work"/prefix/lib/python3*/dist-packages 2>/dev/null | head -1)"
if [ -n "$pkg" ] && [ -d "$pkg/vantage" ]; then
  export PYTHONPATH="$pkg"
  cp "$work/prefix/share/vantage/labs/lab2-gaussian-vs-entropy/answers.yaml" .
  /usr/bin/python3 lab2.py
  expect_fail "not answered (a number)"
  /usr/bin/python3 "$source_dir/tests/labs/lab2/python/lab2.py"
  "$vantage" --log-level warn lab check 2 | tee "$work/out.txt"
  grep -q "checks passed: well done" "$work/out.txt"
  echo "lab 2 in Python: the starter script leaves the answers empty, the solution's pass"
fi
