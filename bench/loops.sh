#!/bin/sh
# Key loops per model: segments, loops by source, stage time. `bench/loops.sh [MESH...]`
# (default: every model in ../shared/meshes and every built-in shape).
set -eu
cd "$(dirname "$0")/.."
. bench/common.sh
printf '%-24s %8s %5s %9s %5s %8s\n' model segments sdf fallback total loops_s
for mesh in "$@"; do
  "$bin" run "$mesh" --stop-after loops -q -o "$tmp/out" >/dev/null
  python3 - "$mesh" "$tmp/out/ropenet.json" <<'PY'
import json, os, sys
mesh, path = sys.argv[1:3]
j = json.load(open(path))
s = j["key_loops_summary"]
name = mesh if mesh.startswith("shape:") else os.path.basename(mesh)
print(f"{name:<24} {s['segments']:>8} {s['sdf']:>5} {s['fallback']:>9} {len(j['key_loops']):>5} {j['timings_s']['loops']:>8.2f}")
PY
done
