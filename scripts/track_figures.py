#!/usr/bin/python3
"""Figures of a turnlab tracking study (`turnlab track`, docs/tracking.md).

Usage:
    scripts/track_figures.py STUDY_DIR [--dpi 150]

Reads STUDY_DIR/track.csv (run_id, cell, seed, flow_rate_vph, planner, the swept columns,
status, the tracking columns) and writes, for every swept column C (the columns between
`planner` and `status`), STUDY_DIR/figures/track_C.png: the per-run RMS of the lateral,
station, heading and speed error of the executed (Bullet) against the planned motion, and the
share of checked plans on which the two drivability models disagree, against the values of C,
one colour per planner (points per run, line through the means).

Exit status: 0, 2 when track.csv or a column is missing or a value is not a number (the message
names the file, line and column), 1 on any other failure. Deterministic output (Agg backend, no
time stamp or version in the PNG metadata).
"""

import argparse
import csv
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:
    sys.stderr.write(
        "track_figures: error: %s (interpreter %s); install python3-matplotlib "
        "(scripts/install-deps.sh) and run with /usr/bin/python3\n" % (e, sys.executable)
    )
    sys.exit(2)

PANELS = (
    ("lateral_rms_m", "lateral RMS [m]"),
    ("longitudinal_rms_m", "station RMS [m]"),
    ("heading_rms_rad", "heading RMS [rad]"),
    ("speed_rms_mps", "speed RMS [m/s]"),
)
COLORS = {"icmp": "#1f77b4", "pf": "#d62728", "gap": "#2ca02c"}


class InputError(Exception):
    pass


def number(text, where):
    if text in ("", "nan"):
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise InputError("%s: %r is not a number" % (where, text))


def read(path):
    if not os.path.exists(path):
        raise InputError("%s: no such file (run `turnlab track` first)" % path)
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header is None:
            raise InputError("%s: empty file" % path)
        for need in ("planner", "status") + tuple(c for c, _ in PANELS) + (
            "drivability_checked",
            "drivability_kinematic_only",
            "drivability_bullet_only",
        ):
            if need not in header:
                raise InputError("%s: missing column %s" % (path, need))
        rows = []
        for line, values in enumerate(reader, start=2):
            if len(values) != len(header):
                raise InputError("%s:%d: expected %d fields, got %d" % (path, line, len(header), len(values)))
            rows.append((line, dict(zip(header, values))))
    swept = header[header.index("planner") + 1 : header.index("status")]
    return swept, rows


def sort_key(v):
    try:
        return (0, float(v), v)
    except ValueError:
        return (1, 0.0, v)


def figure(path, column, rows, dpi):
    values = sorted({r[column] for _, r in rows}, key=sort_key)
    numeric = all(sort_key(v)[0] == 0 for v in values)
    xs = {v: (float(v) if numeric else i) for i, v in enumerate(values)}
    planners = sorted({r["planner"] for _, r in rows})
    fig, axes = plt.subplots(1, len(PANELS) + 1, figsize=(4.0 * (len(PANELS) + 1), 3.6))
    panels = list(PANELS) + [("disagree", "drivability disagreement [%]")]
    for ax, (name, label) in zip(axes, panels):
        for p in planners:
            by_value = {}
            for line, r in rows:
                if r["planner"] != p or r["status"] == "error":
                    continue
                where = "track.csv:%d: column %s" % (line, name)
                if name == "disagree":
                    checked = number(r["drivability_checked"], where)
                    off = number(r["drivability_kinematic_only"], where) + number(
                        r["drivability_bullet_only"], where
                    )
                    y = 100.0 * off / checked if checked > 0 else math.nan
                else:
                    y = number(r[name], where)
                if not math.isnan(y):
                    by_value.setdefault(r[column], []).append(y)
            color = COLORS.get(p, "#7f7f7f")
            for v, ys in by_value.items():
                ax.plot([xs[v]] * len(ys), ys, "o", color=color, alpha=0.35, markersize=3)
            means = [(xs[v], sum(by_value[v]) / len(by_value[v])) for v in values if v in by_value]
            if means:
                ax.plot([m[0] for m in means], [m[1] for m in means], "-", color=color, label=p)
        ax.set_xlabel(column)
        ax.set_ylabel(label)
        if not numeric:
            ax.set_xticks([xs[v] for v in values], values)
        ax.grid(alpha=0.3)
    axes[0].legend(title="planner")
    fig.suptitle("executed (Bullet) vs planned motion against %s" % column)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi, metadata={"Software": None})
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study_dir")
    parser.add_argument("--dpi", type=int, default=120)
    args = parser.parse_args(argv)
    try:
        swept, rows = read(os.path.join(args.study_dir, "track.csv"))
        columns = swept or ["planner"]
        os.makedirs(os.path.join(args.study_dir, "figures"), exist_ok=True)
        for c in columns:
            figure(os.path.join(args.study_dir, "figures", "track_%s.png" % c), c, rows, args.dpi)
    except InputError as e:
        sys.stderr.write("track_figures: error: %s\n" % e)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
