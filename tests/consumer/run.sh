#!/usr/bin/env bash
# Installs the build into a temporary prefix, builds this consumer against it with
# find_package(vantage), and runs the installed `vantage` with the new plugin.
set -euo pipefail
build_dir="$1"; source_dir="$2"
work="$(mktemp -d /tmp/vantage-consumer.XXXXXX)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$source_dir/tests/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" -j 2 >/dev/null
export VANTAGE_PLUGIN_PATH="$work/build/plugins"
"$work/prefix/bin/vantage" plugins | grep -q "unknown_count" || { echo "installed vantage does not list unknown_count"; exit 1; }
"$work/prefix/bin/vantage" plugins | grep -q "gaussian" || { echo "installed vantage lost its own plugins"; exit 1; }
"$work/prefix/bin/vantage" --log-level warn run "$source_dir/configs/thesis.yaml" --out "$work/run" \
  --set "scorer={type: unknown_count}" --set termination.max_views=1 --set output.save_clouds=false
python3 - "$work/run/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["status"] == "success", s
assert s["plugins"]["scorer"] == "unknown_count", s["plugins"]
assert s["unknown_cells_final"] < s["unknown_cells_initial"], s
print("consumer plugin ran: unknown cells", s["unknown_cells_initial"], "->", s["unknown_cells_final"])
PY
# The benchmarks' OpenVDB peer is a module the installed library loads from lib/vantage/.
"$work/prefix/bin/vantage" bench scale --resolutions 0.05 --targets 0.3 --ray-steps 16 --reference-views 1 --json \
  > "$work/scale.json"
python3 - "$work/scale.json" <<'PY'
import json, sys
view = json.load(open(sys.argv[1]))["points"][0]["view"]
assert view["openvdb_max_rel_diff"] == 0.0 and view["openvdb_s"] > 0, view
print("installed OpenVDB peer scored", view["views"], "views as the fast engine does")
PY

# `import vantage` from the installed prefix (where pybind11 was found): the package finds its
# core library by RPATH and the plugins beside it, the consumer's by VANTAGE_PLUGIN_PATH.
pkg="$(ls -d "$work"/prefix/lib/python3*/dist-packages 2>/dev/null | head -1)"
if [ -d "$build_dir/python/vantage" ]; then
  [ -n "$pkg" ] && [ -f "$pkg/vantage/__init__.py" ] || { echo "the vantage Python package was not installed"; exit 1; }
  PYTHONPATH="$pkg" /usr/bin/python3 - "$work" "$source_dir/configs/thesis.yaml" <<'PY'
import sys, numpy as np, vantage
work, config = sys.argv[1], sys.argv[2]
assert vantage.__file__.startswith(work + "/prefix/"), vantage.__file__
names = {p["name"] for p in vantage.plugins("scorer")}
assert {"gaussian", "unknown_count"} <= names, names
cfg = vantage.load_config(config)
views = vantage.initial_views(cfg)
mine = vantage.Scorer(cfg, scorer="unknown_count").score(views)
assert mine.shape == (len(views),) and mine.min() > 0, mine
print("installed vantage module:", vantage.__version__, len(names), "scorers; unknown_count scores", mine[:3])
PY
fi
