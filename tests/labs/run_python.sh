#!/usr/bin/env bash
# Lab 1's Python variant as a student does it, with the installed Vantage: the starter's
# lab1_gains.py (docs/labs/lab1-first-scorer/python/) must FAIL its checker with the hint a
# student needs, the instructors' (tests/labs/lab1/python/) must pass every check, and the lab's
# config must fly with it.
#   run_python.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build_dir="$1"; source_dir="$2"
work="$(mktemp -d /tmp/vantage-lab1py.XXXXXX)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
vantage="$work/prefix/bin/vantage"
cp -r "$work/prefix/share/vantage/labs/lab1-first-scorer/python" "$work/starter"
cd "$work/starter"
set +e
"$vantage" --log-level warn lab check 1 --dir . >"$work/starter.txt" 2>&1
rc=$?
set -e
cat "$work/starter.txt"
[ "$rc" -eq 1 ] || { echo "the starter's check exited $rc, expected 1 (a failed check)"; exit 1; }
for text in "PASS  lab1_gains.py is in" "FAIL  lab1_gains.unknown_count, empty map" \
            "Hint: 16 rays each cross 4 never-observed cells"; do
  grep -qF -- "$text" "$work/starter.txt" || { echo "the starter's report lacks: $text"; exit 1; }
done
cp -r "$work/prefix/share/vantage/labs/lab1-first-scorer/python" "$work/solution"
cp "$source_dir/tests/labs/lab1/python/lab1_gains.py" "$work/solution/"
cd "$work/solution"
"$vantage" --log-level warn lab check 1 --dir . | tee "$work/solution.txt"
grep -q "checks passed: well done" "$work/solution.txt"
grep -qF "lab1_gains.entropy equals the shipped entropy" "$work/solution.txt"
"$vantage" --log-level warn run lab1.yaml --out results/lab1 --set termination.max_views=2 --set output.save_clouds=false \
  --set modeler.method=none >/dev/null
/usr/bin/python3 -c "import json; s = json.load(open('results/lab1/summary.json')); assert s['status'] == 'success', s; print('lab1.yaml flew:', s['unknown_cells_initial'], '->', s['unknown_cells_final'])"
echo "lab 1 in Python: the starter fails its checker, the solution passes, the lab's config flies"
