#!/usr/bin/env bash
# A lab as a student gets it, and as the instructors solved it: installs the build into a
# temporary prefix, copies the lab's folder from the installed share/vantage/labs, builds its
# starter code out of tree with find_package(vantage) and requires its checker to FAIL with the
# words a student needs ($5, a fragment of the report), then builds the same folder with the
# solutions of tests/labs/labN/ and requires every check to pass, through `vantage lab check`
# and through the lab's own ctest.
#   run.sh BUILD_DIR SOURCE_DIR N LAB_FOLDER EXPECTED_STARTER_TEXT
set -euo pipefail
build_dir="$1"; source_dir="$2"; n="$3"; folder="$4"; expected="$5"
work="$(mktemp -d /tmp/vantage-lab$n.XXXXXX)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
vantage="$work/prefix/bin/vantage"

build() {  # folder
  cmake -S "$1" -B "$1/build" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
  cmake --build "$1/build" -j 2 >/dev/null
}

cp -r "$work/prefix/share/vantage/labs/$folder" "$work/starter"  # as a student copies it
build "$work/starter"
set +e
"$vantage" --log-level warn lab check "$n" --dir "$work/starter/build" >"$work/starter.txt" 2>&1
rc=$?
set -e
cat "$work/starter.txt"
[ "$rc" -eq 1 ] || { echo "the starter code's check exited $rc, expected 1 (a failed check)"; exit 1; }
grep -qF -- "$expected" "$work/starter.txt" || { echo "the starter's report lacks: $expected"; exit 1; }

cp -r "$work/prefix/share/vantage/labs/$folder" "$work/solution"
cp "$source_dir/tests/labs/lab$n"/*.cpp "$work/solution/"
build "$work/solution"
"$vantage" --log-level warn lab check "$n" --dir "$work/solution/build" | tee "$work/solution.txt"
grep -q "checks passed: well done" "$work/solution.txt"
ctest --test-dir "$work/solution/build" --output-on-failure >/dev/null || { echo "the lab's ctest failed on the solution"; exit 1; }
echo "lab $n: the starter fails its checker, the solution passes"
