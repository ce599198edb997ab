#!/usr/bin/python3
"""The recorded yield curve beside the driver model's threshold rule (docs/real-data.md).

    turnlab intent eval --data import/GL/interactions.csv --curve --json > curve.json
    python3 scripts/yield_curve_figure.py curve.json yield_curve.png [--h-mean -0.15] [--h-sd 0.05]
        [--sim LABEL=SIM_CURVE.json ...] [--model LABEL=MEAN,SD ...]

Recorded: the share of yields among the scored interactions of each ã_c bin (marker area by the
count; the open end bins drawn one unit beyond their edge). --sim adds the same curve measured on
simulated runs (their tracks.csv through turnlab data import, then intent eval --curve --json),
slightly shifted sideways so the markers do not hide each other. Model: a driver yields when ã_c
exceeds its threshold H_i ~ N(h_mean, h_sd) (world::DriverParams; DrawDriverTraits does not
clamp it), so the share of drivers who yield at ã_c is the normal CDF there; the yield-delay rule
is not in it. --model adds further threshold distributions (e.g. the --fit-drivers fit); with
--model the --h-mean/--h-sd curve is drawn only when they are given.
"""

import argparse
import json
import math
import sys


def model_share(x, mean, sd):
    """P(H_i < x) for H_i ~ N(mean, sd) (a step at the mean for sd = 0)."""
    if sd <= 0.0:
        return 1.0 if x > mean else 0.0
    return 0.5 * (1.0 + math.erf((x - mean) / (sd * math.sqrt(2.0))))


def read_curve(path):
    with open(path) as f:
        result = json.load(f)
    if "curve" not in result:
        sys.exit("error: %s: no \"curve\" (run turnlab intent eval with --curve --json)" % path)
    return result


def labelled(text, what):
    if "=" not in text:
        sys.exit("error: %s %r: expected LABEL=VALUE" % (what, text))
    label, value = text.split("=", 1)
    return label, value


def points(result, shift):
    xs, shares, sizes = [], [], []
    for b in result["curve"]:
        if b["records"] == 0:
            continue
        xs.append(bin_centre(b["lo"], b["hi"]) + shift)
        shares.append(100.0 * b["yields"] / b["records"])
        sizes.append(10.0 + 2.0 * min(b["records"], 300))
    return xs, shares, sizes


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
    parser.add_argument("--h-mean", type=float, default=None)
    parser.add_argument("--h-sd", type=float, default=None)
    parser.add_argument("--sim", action="append", default=[], help="LABEL=CURVE.json")
    parser.add_argument("--model", action="append", default=[], help="LABEL=MEAN,SD")
    args = parser.parse_args(argv)
    result = read_curve(args.curve_json)
    sims = []
    for text in args.sim:
        label, path = labelled(text, "--sim")
        sims.append((label, read_curve(path)))
    models = []
    if not args.model or args.h_mean is not None or args.h_sd is not None:
        mean = -0.15 if args.h_mean is None else args.h_mean
        sd = 0.05 if args.h_sd is None else args.h_sd
        models.append(("driver model: yields when ã_c > H_i, H_i ~ N(%g, %g)" % (mean, sd),
                       mean, sd))
    for text in args.model:
        label, value = labelled(text, "--model")
        try:
            mean, sd = (float(v) for v in value.split(","))
        except ValueError:
            sys.exit("error: --model %r: expected LABEL=MEAN,SD" % text)
        models.append(("%s: N(%.2f, %.2f)" % (label, mean, sd), mean, sd))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    xs, shares, sizes = points(result, 0.0)
    all_x = list(xs)
    for _, r in sims:
        all_x += points(r, 0.0)[0]
    lo = min(all_x + [-4.0])
    hi = max(all_x + [3.0])
    grid = [lo + (hi - lo) * k / 400.0 for k in range(401)]
    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    styles = ["-", "--", ":", "-."]
    for k, (label, mean, sd) in enumerate(models):
        ax.plot(grid, [100.0 * model_share(x, mean, sd) for x in grid], "C%d" % (1 + k),
                linestyle=styles[k % len(styles)], label=label)
    ax.scatter(xs, shares, s=sizes, color="C0", zorder=3,
               label="recorded (%d %s interactions), area ~ count"
               % (result.get("records", 0), result.get("control", "")))
    markers = ["s", "^", "D", "v"]
    for k, (label, r) in enumerate(sims):
        sx, sy, ss = points(r, 0.12 * (k + 1))
        ax.scatter(sx, sy, s=ss, marker=markers[k % len(markers)], facecolors="none",
                   edgecolors="C%d" % (1 + len(models) + k), zorder=4,
                   label="%s (%d interactions)" % (label, r.get("records", 0)))
    ax.set_xlabel("ã_c at the decision instant [m/s²]")
    ax.set_ylabel("share of oncoming drivers who yield [%]")
    ax.set_ylim(-5, 105)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out_png, dpi=110)
    print("written to %s" % args.out_png)


if __name__ == "__main__":
    main(sys.argv[1:])
