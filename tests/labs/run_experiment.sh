#!/usr/bin/env bash
# The experiment lab (lab 2) as a student does it, with the installed Vantage: the checker must
# fail before the sweep ran and with the starter's empty answers, each with its hint, then pass
# once the instructors' solution (tests/labs/lab2/answer.py, reading the runs independently of
# the checker) has filled answers.yaml from the student's own sweep.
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
