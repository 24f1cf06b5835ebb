#!/usr/bin/env python3
# Per-object figures of the tight net from a `ropenet batch` folder (docs/benchmarks.md):
# knots, edges, rope length, the worst knot at one tension (frictionless and held by half the
# friction coefficient), edges shorter than a knot, the stage times, and how the run ended.
#   python3 bench/tight_nets.py OUT_FOLDER
import json
import os
import statistics
import sys


def record(folder, name):
    path = os.path.join(folder, "logs", name + ".record.json")
    return json.load(open(path)) if os.path.exists(path) else {}


def row(folder, name):
    rec = record(folder, name)
    path = os.path.join(folder, name, "ropenet.json")
    status = rec.get("status", "?")
    message = rec.get("message", "")
    if not os.path.exists(path):
        return {"name": name, "status": status, "message": message, "net": False, "seconds": rec.get("seconds", 0)}
    j = json.load(open(path))
    t = j.get("tightening") or {}
    one = t.get("one_tension") or {}
    length_unit = t.get("length_after_unit") or 0
    model_length = sum(e["length"] for e in j["edges"])
    to_model = model_length / length_unit if length_unit else 1
    knot = t.get("knot_size_unit", 0) * to_model
    timings = j.get("timings_s", {})
    return {
        "name": name, "status": status, "message": message, "net": bool(t), "seconds": rec.get("seconds", 0),
        "knots": len(j["nodes"]), "edges": len(j["edges"]),
        "rope_m": j.get("metrics", {}).get("rope_length_m"),
        "frictionless": one.get("max_frictionless"), "held": one.get("max_friction_held"),
        "sliding": one.get("sliding_knots"), "holds": one.get("holds"),
        "short": sum(1 for e in j["edges"] if e["length"] < 0.999 * knot),
        "select_s": timings.get("select", 0), "tighten_s": timings.get("tighten", 0),
        "repair_s": timings.get("repair", 0), "total_s": timings.get("total", 0),
    }


def fmt(x, digits=2):
    return "—" if x is None else f"{x:.{digits}f}"


def main():
    folder = sys.argv[1]
    names = {n for n in os.listdir(folder) if os.path.isdir(os.path.join(folder, n)) and n != "logs"}
    logs = os.path.join(folder, "logs")
    if os.path.isdir(logs):  # runs that wrote no folder (no net) have a record only
        names |= {n[: -len(".record.json")] for n in os.listdir(logs) if n.endswith(".record.json")}
    names = sorted(names)
    rows = [row(folder, n) for n in names]
    print("| object | end | knots | edges | rope m | worst frictionless | worst held (½μ) | sliding knots | edges < knot | select s | tighten s | repair s | run s |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        if not r["net"]:
            print(f"| {r['name']} | {r['status']} | | | | | | | | | | | {fmt(r['seconds'], 1)} |")
            continue
        print(f"| {r['name']} | {r['status']} | {r['knots']} | {r['edges']} | {fmt(r['rope_m'], 1)} | {fmt(r['frictionless'])} | "
              f"{fmt(r['held'])} | {r['sliding']} | {r['short']} | {fmt(r['select_s'])} | {fmt(r['tighten_s'])} | "
              f"{fmt(r['repair_s'])} | {fmt(r['seconds'], 1)} |")
    nets = [r for r in rows if r["net"]]
    print()
    print(f"{len(rows)} objects, {sum(r['status'] == 'ok' for r in rows)} ok end to end: {len(nets)} tightened nets written, {sum(1 for r in nets if r['holds'])} hold at one tension; "
          f"{sum(r['short'] > 0 for r in nets)} with an edge shorter than a knot.")
    if nets:
        print(f"knots: median {statistics.median(r['knots'] for r in nets)}, most {max(r['knots'] for r in nets)}; "
              f"run seconds: median {statistics.median(r['seconds'] for r in rows):.1f}, most {max(r['seconds'] for r in rows):.1f}")
    print()
    print("Without a net:")
    for r in rows:
        if not r["net"]:
            print(f"- {r['name']}: {r['status']}: {r['message']}")


if __name__ == "__main__":
    main()
