#!/bin/sh
# Curve selection per model: knots, edges, rope length before tightening, program size, solve
# rounds and time, relaxations. `bench/select.sh [MESH...]` (default: every shared model and
# built-in shape).
set -eu
cd "$(dirname "$0")/.."
. bench/common.sh
printf '| model | knots | edges | length | curves | vars | rows | solves | solve s | select s | relaxations |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n'
for mesh in "$@"; do
  if ! "$bin" run "$mesh" --stop-after select -q -o "$tmp/out" 2>"$tmp/err"; then
    printf '| %s | failed: %s |\n' "$(basename "$mesh")" "$(tail -1 "$tmp/err")"
    continue
  fi
  python3 - "$mesh" "$tmp/out/ropenet.json" <<'PY'
import json, os, sys
mesh, path = sys.argv[1:3]
j = json.load(open(path))
s, m = j["selection"], j["metrics"]
name = mesh if mesh.startswith("shape:") else os.path.basename(mesh)
relax = "; ".join(r.split(" (")[0] for r in s["relaxations"]) or "—"
print(f"| {name} | {m['node_count']} | {m['edge_count']} | {s['length_before_tightening_unit']:.2f} | {s['selected']}/{s['candidates']} | {s['variables']} | {s['rows']} | {s['rounds']} | {s['solve_seconds']:.2f} | {j['timings_s']['select']:.2f} | {relax} |")
PY
done
