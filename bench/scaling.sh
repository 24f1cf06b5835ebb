#!/bin/sh
# Scaling and resolution invariance (DESIGN §7). One model, remeshed by our own intake to about
# 5k, 20k, 80k and 320k faces (`--stop-after intake --target-faces N`: the same surface, finer
# triangles), then each version run through the whole pipeline (which remeshes it to its
# default 20k faces). Prints time and peak memory per stage, and the spread of knots and rope
# length across the four resolutions.
#   bench/scaling.sh [MESH]      default: ../shared/meshes/spot.obj;  MASS (kg, default 100)
set -eu
cd "$(dirname "$0")/.."
bin=./build/ropenet
[ -x "$bin" ] || { echo "build first (make build)"; exit 1; }
mesh=${1:-../shared/meshes/spot.obj}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for n in 5000 20000 80000 320000; do
  "$bin" run "$mesh" --stop-after intake --target-faces $n -q -o "$tmp/remesh-$n"
  cp "$tmp/remesh-$n/surface.obj" "$tmp/res-$n.obj"
done
for n in 5000 20000 80000 320000; do
  /usr/bin/time -f "%M" -o "$tmp/rss-$n" "$bin" run "$tmp/res-$n.obj" --json-log --mass-kg "${MASS:-100}" \
    -o "$tmp/out-$n" 2>"$tmp/log-$n" || true
done
python3 - "$tmp" <<'PY'
import json, os, statistics, sys
tmp = sys.argv[1]
stages = ["intake", "loops", "field", "curves", "select", "tighten", "hoist", "assembly"]
rows = []
for n in [5000, 20000, 80000, 320000]:
    facts, secs, peaks, error = {}, {}, {}, ""
    for line in open(f"{tmp}/log-{n}"):
        line = line.strip()
        if line.startswith("ropenet: error: "): error = line[16:]
        if not line.startswith("{"): continue
        e = json.loads(line)
        if e["event"] == "fact": facts[e["key"]] = e["value"]
        if e["event"] == "stage_end": secs[e["stage"]] = e["seconds"]; peaks[e["stage"]] = e.get("peak_mb", 0)
    rss = int(open(f"{tmp}/rss-{n}").read().split()[-1]) / 1024
    rows.append((n, facts, secs, peaks, rss, error))
print("| faces in | " + " | ".join(f"{s} s (MB)" for s in stages) + " | total s | peak MB | knots | rope m | result |")
print("|---:|" + "---:|" * (len(stages) + 4) + "---|")
for n, f, s, p, rss, err in rows:
    cells = [f"{s[k]:.2f} ({p[k]:.0f})" if k in s else "" for k in stages]
    rope = f.get("rope_length_unit", 0) * f.get("meters_per_unit_frame", 0)
    print(f"| {int(f.get('faces_in', n))} | " + " | ".join(cells) + f" | {sum(s.values()):.2f} | {rss:.0f} | "
          f"{int(f.get('knots', 0))} | {rope:.3f} | {err or 'written'} |")
knots = [r[1].get("knots") for r in rows if "knots" in r[1]]
ropes = [r[1]["rope_length_unit"] * r[1]["meters_per_unit_frame"] for r in rows if "rope_length_unit" in r[1]]
if knots:
    print(f"\nResolution spread: knots {min(knots)}–{max(knots)}; rope length {min(ropes):.3f}–{max(ropes):.3f} m "
          f"({100 * (max(ropes) - min(ropes)) / statistics.mean(ropes):.1f} % of the mean)")
PY
