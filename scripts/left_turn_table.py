#!/usr/bin/python3
"""Left turns of a `turnlab data import` folder as one table row (docs/real-data.md).

    python3 scripts/left_turn_table.py IMPORT_DIR [--entry E --exit S] [--control priority]
        [--tracks vehicle_tracks_*.csv] [--label NAME] [--header]

Prints the median [10 %, 90 %] of left_turns.csv's times, speeds, lateral acceleration and turn
geometry for the left turns of the given arms and approach control, and with --tracks (the track
files given to the import, in the same order) the oncoming side of their pairs: the through
vehicles of the arm opposite the turns' entry per hour of each file, and the speed of the oncoming
vehicle of each pair when its centre passes the conflict point P (interactions.csv).
"""

import argparse
import csv
import math
import os
import sys
from collections import defaultdict

COLUMNS = [
    ("entry_to_exit_s", "turn start to turn end [s]", 2),
    ("entry_speed_mps", "speed at turn start [m/s]", 2),
    ("min_speed_mps", "min speed [m/s]", 2),
    ("exit_speed_mps", "speed at turn end [m/s]", 2),
    ("peak_lat_accel_mps2", "peak lateral acc. [m/s²]", 2),
    ("waiting_s", "waiting [s]", 1),
    ("turn_length_m", "turn path length [m]", 1),
    ("turn_radius_m", "mean turn radius [m]", 1),
]


def quantile(xs, q):
    xs = sorted(xs)
    return xs[int(q * (len(xs) - 1) + 0.5)]


def summary(xs, decimals):
    xs = [x for x in xs if x is not None and math.isfinite(x)]
    if not xs:
        return "–"
    f = "%%.%df" % decimals
    return (f + " [" + f + ", " + f + "]") % (quantile(xs, 0.5), quantile(xs, 0.1),
                                             quantile(xs, 0.9))


def number(s):
    return float(s) if s not in ("", None) else None


def read_csv(path):
    if not os.path.exists(path):
        sys.exit("error: %s: no such file (run turnlab data import first)" % path)
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def oncoming_side(folder, turns, track_files):
    """Flow of the opposite arm's through vehicles [veh/h] per file and the oncoming speeds at P."""
    keys = {(t["file"], t["track_id"]) for t in turns}
    entry_arms = {t["entry_arm"] for t in turns}
    manoeuvres = read_csv(os.path.join(folder, "manoeuvres.csv"))
    pairs = [p for p in read_csv(os.path.join(folder, "interactions.csv"))
             if (p["file"], p["left_track"]) in keys]
    wanted = defaultdict(dict)  # file -> oncoming track -> time it passes P
    for p in pairs:
        wanted[p["file"]][p["oncoming_track"]] = float(p["t_oncoming_s"])
    opposite = {"E": "W", "W": "E", "N": "S", "S": "N", "NE": "SW", "SW": "NE", "NW": "SE",
                "SE": "NW"}
    arms = {opposite[a] for a in entry_arms if a in opposite}
    through = defaultdict(int)
    for m in manoeuvres:
        if m["manoeuvre"] == "through" and m["entry_arm"] in arms:
            through[m["file"]] += 1
    flows, speeds = [], []
    for index, path in enumerate(track_files):
        file = str(index)
        t_lo, t_hi = math.inf, -math.inf
        samples = defaultdict(list)
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                t = int(row["timestamp_ms"]) / 1000.0
                t_lo, t_hi = min(t_lo, t), max(t_hi, t)
                if row["track_id"] in wanted.get(file, {}):
                    samples[row["track_id"]].append(
                        (t, math.hypot(float(row["vx"]), float(row["vy"]))))
        if t_hi > t_lo:
            flows.append(3600.0 * through.get(file, 0) / (t_hi - t_lo))
        for track, t_p in wanted.get(file, {}).items():
            near = min(samples.get(track, []), key=lambda s: abs(s[0] - t_p), default=None)
            if near is not None:
                speeds.append(near[1])
    return flows, speeds, len(pairs)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder")
    parser.add_argument("--entry", help="entry arm of the turns (e.g. E: they come from the east)")
    parser.add_argument("--exit", help="exit arm")
    parser.add_argument("--control", default="priority", help="approach control (or 'all')")
    parser.add_argument("--tracks", nargs="*", default=[])
    parser.add_argument("--label", default=None)
    parser.add_argument("--header", action="store_true")
    args = parser.parse_args(argv)
    turns = [t for t in read_csv(os.path.join(args.folder, "left_turns.csv"))
             if (args.entry is None or t["entry_arm"] == args.entry)
             and (args.exit is None or t["exit_arm"] == args.exit)
             and (args.control == "all" or t["control"] == args.control)]
    if not turns:
        sys.exit("error: %s: no left turns of entry %s, exit %s, control %s"
                 % (args.folder, args.entry, args.exit, args.control))
    cells = [args.label or args.folder, str(len(turns))]
    cells += [summary([number(t.get(c)) for t in turns], d) for c, _, d in COLUMNS]
    lanes = [int(t["lanes_crossed"]) for t in turns if t.get("lanes_crossed")]
    cells.append("%d" % quantile(lanes, 0.5) if lanes and max(lanes) > 0 else "–")
    cells.append(summary([number(t.get("lane_width_m")) for t in turns], 2))
    header = ["left turns (median [10 %, 90 %])", "turns"] + [n for _, n, _ in COLUMNS]
    header += ["oncoming lanes crossed (median)", "their width [m]"]
    if args.tracks:
        flows, speeds, n_pairs = oncoming_side(args.folder, turns, args.tracks)
        cells += [summary(flows, 0), "%s (%d pairs)" % (summary(speeds, 2), len(speeds))]
        header += ["opposite through flow per file [veh/h]", "oncoming speed at P [m/s]"]
    if args.header:
        print("| " + " | ".join(header) + " |")
        print("| " + " | ".join(["---"] * len(header)) + " |")
    print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
