#!/bin/sh
# The corpus run (DESIGN §7): every shared model and built-in shape through `ropenet batch`,
# one model at a time on all cores, and the summary (per model and medians) printed.
#   bench/corpus.sh [OUT] [batch options…]     default OUT: build/bench-corpus (resumable:
#                                              delete it to measure again)
# Mass: MASS kg for every model (default 100, as bench/hoist.sh), so the hoist verdicts compare.
set -eu
cd "$(dirname "$0")/.."
bin=./build/ropenet
[ -x "$bin" ] || { echo "build first (make build)"; exit 1; }
out=${1:-build/bench-corpus}
[ $# -gt 0 ] && shift
shapes=$("$bin" shapes | awk '{printf "shape:%s ", $1}')
# shellcheck disable=SC2086
"$bin" batch ../shared/meshes $shapes -o "$out" --jobs 1 --timeout-s 600 --mass-kg "${MASS:-100}" "$@"
cat "$out/summary.md"
# The repair loop per model, from each result's attempts (docs/method/repair.md).
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
print("\n| model | tries | kept | answering tighten | answering hoist | repair s |\n|---|---:|---:|---:|---:|---:|")
for name in sorted(os.listdir(out)):
    path = os.path.join(out, name, "ropenet.json")
    if not os.path.isfile(path):
        continue
    j = json.load(open(path))
    a = j.get("attempts", [])
    kept = sum(x["outcome"].startswith("kept") for x in a)
    by = lambda s: sum(x["stage"] == s for x in a)
    print(f"| {name} | {len(a)} | {kept} | {by('tighten')} | {by('hoist')} | {j['timings_s'].get('repair', 0):.2f} |")
PY
python3 bench/tight_nets.py "$out"
