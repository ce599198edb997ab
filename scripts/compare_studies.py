#!/usr/bin/python3
"""Two studies' results.csv side by side per flow group and planner (docs/results.md).

    python3 scripts/compare_studies.py A/results.csv B/results.csv [--labels A,B]

Per flow group (the cell) and planner: runs, mean travel time (timeouts censored at the run
duration, as table.md), mean PET over the runs with a conflict (PET <= 8 s), collisions, timeouts,
and Table 1 (the intention prediction's records, accuracy and recall, preempt positive) summed
over the runs. Rows are "A / B".
"""

import argparse
import csv
import math
import sys
from collections import OrderedDict


def number(s):
    try:
        x = float(s)
    except (TypeError, ValueError):
        return math.nan
    return x


def summarise(path):
    groups = OrderedDict()
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            g = groups.setdefault((r["cell"], r["planner"]), {
                "runs": 0, "tt": [], "pet": [], "collisions": 0, "timeouts": 0,
                "tp": 0, "fp": 0, "tn": 0, "fn": 0})
            g["runs"] += 1
            g["tt"].append(number(r["travel_time_s"]))
            if r["no_conflict"] not in ("1", "true") and math.isfinite(number(r["pet_s"])):
                g["pet"].append(number(r["pet_s"]))
            g["collisions"] += 1 if r["status"] == "collision" else 0
            g["timeouts"] += 1 if r["timed_out"] in ("1", "true") else 0
            for k in ("tp", "fp", "tn", "fn"):
                g[k] += int(number(r["pred_" + k]) if math.isfinite(number(r["pred_" + k])) else 0)
    return groups


def mean(xs):
    xs = [x for x in xs if math.isfinite(x)]
    return sum(xs) / len(xs) if xs else math.nan


def table1(g):
    n = g["tp"] + g["fp"] + g["tn"] + g["fn"]
    if n == 0:
        return "–"
    acc = 100.0 * (g["tp"] + g["tn"]) / n
    pre = g["tp"] + g["fn"]
    rec = "%.1f" % (100.0 * g["tp"] / pre) if pre else "–"
    return "%d, %.1f %%, %s %%" % (n, acc, rec)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("--labels", default="A,B")
    args = parser.parse_args(argv)
    a, b = summarise(args.a), summarise(args.b)
    if set(a) != set(b):
        sys.exit("error: %s and %s hold different flow groups or planners" % (args.a, args.b))
    la, lb = args.labels.split(",")
    print("| flow | planner | mean travel time [s] %s / %s | mean PET [s] | collisions | "
          "timeouts | Table 1 %s: records, accuracy, recall | Table 1 %s |" % (la, lb, la, lb))
    print("| --- | --- | ---: | ---: | ---: | ---: | --- | --- |")
    for key in a:
        ga, gb = a[key], b[key]
        print("| %s | %s | %.2f / %.2f | %.2f / %.2f | %d / %d | %d / %d | %s | %s |" % (
            key[0], key[1], mean(ga["tt"]), mean(gb["tt"]), mean(ga["pet"]), mean(gb["pet"]),
            ga["collisions"], gb["collisions"], ga["timeouts"], gb["timeouts"], table1(ga),
            table1(gb)))


if __name__ == "__main__":
    main(sys.argv[1:])
