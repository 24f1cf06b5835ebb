#!/bin/sh
# Cross field and assistant curves per model: singularities, curves traced and kept, stage
# times. `bench/curves.sh [MESH...]` (default: every shared model and built-in shape).
set -eu
cd "$(dirname "$0")/.."
. bench/common.sh
printf '%-24s %6s %8s %7s %6s %8s %8s\n' model loops singular traced kept field_s curves_s
for mesh in "$@"; do
  "$bin" run "$mesh" --stop-after curves -q -o "$tmp/out" >/dev/null
  python3 - "$mesh" "$tmp/out/ropenet.json" <<'PY'
import json, os, sys
mesh, path = sys.argv[1:3]
j = json.load(open(path))
t, s = j["timings_s"], j["trace_summary"]
name = mesh if mesh.startswith("shape:") else os.path.basename(mesh)
print(f"{name:<24} {len(j['key_loops']):>6} {j['cross_field']['singularity_count']:>8} {s['traced']:>7} {s['kept']:>6} {t['field']:>8.3f} {t['curves']:>8.3f}")
PY
done
