#!/bin/sh
# Intake time and peak memory per model: `bench/intake.sh [MESH...]` (default: every model in
# ../shared/meshes). Runs build/ropenet --stop-after intake three times per model and prints
# the median wall time of the intake stage and the peak resident memory of the process.
set -eu
cd "$(dirname "$0")/.."
bin=./build/ropenet
[ -x "$bin" ] || { echo "build first (make build)"; exit 1; }
[ $# -gt 0 ] || set -- ../shared/meshes/*.obj ../shared/meshes/*.off
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '%-24s %8s %8s %10s %12s\n' model faces_in faces intake_s peak_MB
for mesh in "$@"; do
  name=$(basename "$mesh")
  times=""
  for run in 1 2 3; do
    /usr/bin/time -f '%M' -o "$tmp/mem" "$bin" run "$mesh" --stop-after intake -q -o "$tmp/out" >/dev/null
    t=$(python3 -c "import json;print(json.load(open('$tmp/out/ropenet.json'))['timings_s']['intake'])")
    times="$times $t"
  done
  python3 - "$name" "$tmp/out/ropenet.json" "$tmp/mem" $times <<'PY'
import json, sys
name, path, mem = sys.argv[1:4]
t = sorted(float(x) for x in sys.argv[4:])
j = json.load(open(path))
kb = int(open(mem).read().split()[-1])
print(f"{name:<24} {j['input']['faces']:>8} {j['object']['surface_faces']:>8} {t[len(t)//2]:>10.2f} {kb/1024:>12.1f}")
PY
done
