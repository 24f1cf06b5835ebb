#!/bin/sh
# Tightening per model: length before and after (unit frame), rounds of knot moves, max knot
# residual (tied net, at the tension ratio used) and with one tension (paper eq. 11), least
# tension evenness, tightness (eq. 14), max penetration, stage time — or why the net was not
# written. `bench/tighten.sh [MESH...]` (default: every shared model
# and built-in shape). Runs --stop-after tighten.
set -eu
cd "$(dirname "$0")/.."
. bench/common.sh
printf '| model | before | after | rounds | max residual | one-tension residual | min evenness | tightness | max penetration | tighten s | result |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n'
for mesh in "$@"; do
  name=$(basename "$mesh")
  start=$(date +%s.%N)
  if "$bin" run "$mesh" --stop-after tighten --json-log -o "$tmp/out" 2>"$tmp/err"; then
    python3 - "$name" "$tmp/out/ropenet.json" <<'PY'
import json, sys
name, path = sys.argv[1:3]
j = json.load(open(path)); t = j["tightening"]
print(f"| {name} | {t['length_before_unit']:.2f} | {t['length_after_unit']:.2f} | {t['rounds']} | {t['max_residual']:.3f} | "
      f"{t['one_tension']['max_friction_held']:.3f} | {t['min_tension_evenness']:.2f} | {t['tightness_max']:.3f} | "
      f"{t['max_penetration_unit']:.4f} | {j['timings_s']['tighten']:.2f} | written, balanced |")
PY
  else
    python3 - "$name" "$tmp/err" "$start" "$(date +%s.%N)" <<'PY'
import json, sys
name, path, start, end = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
stages, reason, note = 0.0, "", ""
for line in open(path):
    line = line.strip()
    if line.startswith("{"):
        e = json.loads(line)
        if e.get("event") == "stage_end": stages += e["seconds"]
        if e.get("event") == "note" and e["text"].startswith("rope "): note = e["text"]
    elif line.startswith("ropenet: error:"):
        reason = line[len("ropenet: error: "):].replace("; not written", "")
# The failed stage has no stage_end: its time is the run's less the other stages' (≈).
print(f"| {name} | | | | | | | | | ≈{end - start - stages:.2f} | not written: {reason} ({note}) |")
PY
  fi
done
