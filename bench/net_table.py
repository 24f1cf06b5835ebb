#!/usr/bin/env python3
# The per-object table of a `ropenet batch` folder, as docs/benchmarks.md gives it: each
# object's net (cage or selected), knots, edges, rope length, its worst knot at one tension
# (frictionless / held by half the friction, tightening.one_tension), whether it holds, the
# plan's tilt, the tightening and whole-run times, and the verdict; the totals on stderr.
#   python3 bench/net_table.py OUT
# Reads OUT/summary.csv and OUT/<object>/ropenet.json (absent where no net was written).
import csv
import json
import os
import statistics
import sys


def main(out):
    rows = {r["model"]: r for r in csv.DictReader(open(os.path.join(out, "summary.csv")))}
    print("| object | exit | net | knots | edges | rope m | one-tension residual (frictionless / friction-held) "
          "| holds | tilt ° | tighten s | total s | valid | why not |")
    print("|---|---:|---|---:|---:|---:|---|---|---:|---:|---:|---|---|")
    valid = holds = cages = 0
    for name in sorted(rows):
        r = rows[name]
        ok = r.get("valid") == "yes"
        why = "" if ok else r.get("message", "").split(";")[0].split(" net written")[0][:110]
        path = os.path.join(out, name, "ropenet.json")
        if not os.path.isfile(path):
            print(f"| {name} | {r.get('exit')} | — | | | | | | | | {float(r.get('total_s') or 0):.1f} | no | {why} |")
            continue
        j = json.load(open(path))
        o = j["tightening"].get("one_tension", {}) or {}
        h = j.get("hoist") or {}
        m = j["metrics"]
        valid += ok
        holds += bool(o.get("holds"))
        cages += j["selection"]["status"] == "cage"
        print(f"| {name} | {r.get('exit')} | {j['selection']['status']} | {m['node_count']} | {m['edge_count']} "
              f"| {m['rope_length_m']:.2f} | {o.get('max_frictionless', 0):.3f} / {o.get('max_friction_held', 0):.3f} "
              f"| {'yes' if o.get('holds') else 'no'} | {h.get('tilt_deg', 0) or 0:.1f} "
              f"| {float(r.get('tighten_s') or 0):.2f} | {float(r.get('total_s') or 0):.1f} | {'yes' if ok else 'no'} | {why} |")
    times = [float(r.get("total_s") or 0) for r in rows.values()]
    status = {}
    for r in rows.values():
        status[r["status"]] = status.get(r["status"], 0) + 1
    print(f"\n{len(rows)} objects: {valid} valid; {holds} nets hold at one tension ({cages} cages); "
          f"median run {statistics.median(times):.1f} s, longest {max(times):.1f} s, "
          f"{sum(t > 60 for t in times)} over 60 s; {status}", file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv[1])
