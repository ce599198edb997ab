#!/usr/bin/python3
"""The recorded yield curve beside the driver model's threshold rule (docs/real-data.md).

    turnlab intent eval --data import/GL/interactions.csv --curve --json > curve.json
    python3 scripts/yield_curve_figure.py curve.json yield_curve.png [--h-mean -0.15] [--h-sd 0.05]

Recorded: the share of yields among the scored interactions of each ã_c bin (marker area by the
count; the open end bins drawn one unit beyond their edge). Model: a driver yields when ã_c exceeds
its threshold H_i ~ N(h_mean, h_sd) clamped to 2.5 SD (world::DriverParams defaults), so the
share of drivers who yield at ã_c is the clamped normal CDF there; the yield-delay rule is not in
it.
"""

import argparse
import json
import math
import sys


def model_share(x, mean, sd):
    """P(H_i < x) for H_i ~ N(mean, sd) clamped to mean +- 2.5 sd."""
    if x <= mean - 2.5 * sd:
        return 0.0
    if x >= mean + 2.5 * sd:
        return 1.0
    return 0.5 * (1.0 + math.erf((x - mean) / (sd * math.sqrt(2.0))))


def bin_centre(lo, hi):
    if lo is None:
        return hi - 1.0
    if hi is None:
        return lo + 1.0
    return 0.5 * (lo + hi)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("curve_json")
    parser.add_argument("out_png")
    parser.add_argument("--h-mean", type=float, default=-0.15)
    parser.add_argument("--h-sd", type=float, default=0.05)
    args = parser.parse_args(argv)
    with open(args.curve_json) as f:
        result = json.load(f)
    if "curve" not in result:
        sys.exit("error: %s: no \"curve\" (run turnlab intent eval with --curve --json)"
                 % args.curve_json)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    xs, shares, sizes = [], [], []
    for b in result["curve"]:
        if b["records"] == 0:
            continue
        xs.append(bin_centre(b["lo"], b["hi"]))
        shares.append(100.0 * b["yields"] / b["records"])
        sizes.append(10.0 + 2.0 * b["records"])
    lo = min(xs + [-4.0])
    hi = max(xs + [3.0])
    grid = [lo + (hi - lo) * k / 400.0 for k in range(401)]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(grid, [100.0 * model_share(x, args.h_mean, args.h_sd) for x in grid], "C1-",
            label="driver model: yields when ã_c > H_i, H_i ~ N(%g, %g)" % (args.h_mean, args.h_sd))
    ax.scatter(xs, shares, s=sizes, color="C0", zorder=3,
               label="recorded (%d %s interactions), area ~ count"
               % (result.get("records", 0), result.get("control", "")))
    ax.set_xlabel("ã_c at the decision instant [m/s²]")
    ax.set_ylabel("share of oncoming drivers who yield [%]")
    ax.set_ylim(-5, 105)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out_png, dpi=110)
    print("written to %s" % args.out_png)


if __name__ == "__main__":
    main(sys.argv[1:])
