#!/usr/bin/python3
"""Figures of a turnlab study folder (the paper's Figs. 12-16).

Usage:
    scripts/study_figures.py STUDY_DIR [--only fig13,fig14] [--dpi 150]

Reads (layout of `turnlab study`, docs/studies.md):
    STUDY_DIR/results.csv   one row per run: planner, flow_group, pet_s, travel_time_s, status
    STUDY_DIR/samples.csv   run_id,planner,flow_group,kind,x,y
                            kind = jerk  (x = t [s], y = jerk [m/s^3])
                            kind = cycle (x = oncoming vehicles, y = planner time [ms]); when
                            samples.csv has no cycle rows, STUDY_DIR/cycles.csv
                            (run_id,planner,flow_group,vehicles,ms) is read instead
    STUDY_DIR/case/         run folder of the Fig. 12 case: drivers.csv, scene.json (optional:
                            threshold_h_mps2), ego.csv (optional: the AV's speed)
Writes STUDY_DIR/figures/:
    fig12_case_cooperation.png  a_c and speed over time of the vehicles that interacted (the
                                a_c axis within +-4 m/s^2, AC_AXIS_BOUND; samples beyond it as
                                triangles on the edge, counted in the legend)
    fig13_pet.png               PET per flow group and planner (box + points)
    fig14_travel_time.png       travel time per flow group and planner (box + points)
    fig15_jerk.png              pooled signed jerk samples per flow group and planner (violin),
                                with the share of |jerk| > 1 m/s^3
    fig16_cycle_time.png        planner time per cycle vs oncoming vehicles, median line

Rows of results.csv with status "error" are left out; NaN or empty values are left out of each
plot (a run without a conflict has no PET). Output is deterministic: the Agg backend, a fixed
jitter, no time stamp or version in the PNG metadata.

Exit status: 0 on success, 2 when an input file or column is missing or unreadable (the message
names the file and the column), 1 on any other failure.

Runs with Debian's python3-matplotlib and python3-numpy (scripts/install-deps.sh), hence the
interpreter /usr/bin/python3.
"""

import argparse
import csv
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:  # a Python without Debian's packages (e.g. a pyenv shim)
    sys.stderr.write(
        "study_figures: error: %s (interpreter %s); install python3-matplotlib and "
        "python3-numpy (scripts/install-deps.sh) and run with /usr/bin/python3\n"
        % (e, sys.executable)
    )
    sys.exit(2)

FIGURES = ("fig12", "fig13", "fig14", "fig15", "fig16")
FLOW_GROUP_ORDER = ("low", "medium", "high")
PLANNER_ORDER = ("icmp", "pf", "gap")
PLANNER_LABELS = {"icmp": "ICMP", "pf": "PF", "gap": "gap acceptance"}
PLANNER_COLORS = {"icmp": "#1f77b4", "pf": "#d62728", "gap": "#2ca02c"}
OTHER_COLORS = ("#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf")
UNDEFINED_AC = -999.0  # drivers.csv marks an undefined a_c with this value
DEFAULT_H = -0.15  # [m/s^2] ICMP threshold H (paper eq. 4) when scene.json does not give it
JERK_THRESHOLD = 1.0  # [m/s^3] |jerk| above this counts in the share (paper 5.3.3)
SEVERE_PET = 1.0  # [s] PET below this is a severe conflict (paper 5.3.1)
MAX_POINTS = 400  # points drawn per box (a deterministic subsample beyond this)
# Fig. 12's a_c axis: a_c = 2(d - v_s T_l)/T_l^2 (eq. 3) blows up as T_l -> 0 (1e7 m/s^2 in the
# paper study's case run), so autoscaling would flatten every curve to zero. The axis spans the
# 2nd-98th percentile of the samples (with 0 and H), padded, but never beyond +-AC_AXIS_BOUND:
# the range of the paper's Fig. 12 (about -4..+4 m/s^2), which holds every acceleration the
# driver model acts on (IDM a = 1, b = 1.5, yield_max_decel 3 m/s^2). Samples beyond the axis
# are drawn as triangles on its edge and counted in the legend, not dropped silently.
AC_AXIS_BOUND = 4.0  # [m/s^2]
AC_AXIS_QUANTILES = (2.0, 98.0)  # [%]


class InputError(Exception):
    """A missing or malformed input; the message names the file (and column)."""


# ------------------------------------------------------------------------------------------------
# reading


def read_csv(path, required):
    """Rows of a CSV file as dicts; raises InputError naming the file or the missing column."""
    if not os.path.isfile(path):
        raise InputError("%s: file not found" % path)
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            header = reader.fieldnames or []
            missing = [c for c in required if c not in header]
            if missing:
                raise InputError(
                    "%s: missing column%s %s (header: %s)"
                    % (path, "s" if len(missing) > 1 else "", ", ".join(missing), ",".join(header))
                )
            return list(reader)
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise InputError("%s: cannot read (%s)" % (path, e))


def number(text, path, column, line):
    """A CSV field as float: empty and 'nan' are NaN; anything else unparsable is an error."""
    text = (text or "").strip()
    if text == "" or text.lower() in ("nan", "-nan", "null", "none"):
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise InputError("%s:%d: column %s is not a number: %r" % (path, line, column, text))


def ordered(values, preferred):
    """Distinct values: the preferred ones first in their order, then the rest sorted."""
    present = set(values)
    return [v for v in preferred if v in present] + sorted(present - set(preferred))


def planner_label(p):
    return PLANNER_LABELS.get(p, p)


def planner_colors(planners):
    colors, k = {}, 0
    for p in planners:
        if p in PLANNER_COLORS:
            colors[p] = PLANNER_COLORS[p]
        else:
            colors[p] = OTHER_COLORS[k % len(OTHER_COLORS)]
            k += 1
    return colors


def results_rows(study_dir, column):
    path = os.path.join(study_dir, "results.csv")
    rows = read_csv(path, ["planner", "flow_group", column])
    # (line number in the file, row): numbered before filtering, for messages
    kept = []
    for i, r in enumerate(rows):
        if r.get("status", "") == "error":
            continue
        kept.append((i + 2, r))
    return path, kept


def samples_of_kind(study_dir, kind):
    """(planner, flow_group, x, y) of the samples.csv rows of one kind."""
    path = os.path.join(study_dir, "samples.csv")
    rows = read_csv(path, ["planner", "flow_group", "kind", "x", "y"])
    out = []
    for i, r in enumerate(rows):
        if r["kind"] != kind:
            continue
        out.append(
            (
                r["planner"],
                r["flow_group"],
                number(r["x"], path, "x", i + 2),
                number(r["y"], path, "y", i + 2),
            )
        )
    return path, out


def cycle_samples(study_dir):
    """(planner, vehicles, ms) per planning cycle: samples.csv kind=cycle, else cycles.csv."""
    path, rows = samples_of_kind(study_dir, "cycle")
    if rows:
        return path, [(p, x, y) for p, _, x, y in rows]
    alt = os.path.join(study_dir, "cycles.csv")
    if not os.path.isfile(alt):
        raise InputError(
            "%s: no rows of kind 'cycle' (and no %s) for the planner-time figure" % (path, alt)
        )
    out = []
    for i, r in enumerate(read_csv(alt, ["planner", "vehicles", "ms"])):
        out.append(
            (r["planner"], number(r["vehicles"], alt, "vehicles", i + 2),
             number(r["ms"], alt, "ms", i + 2))
        )
    return alt, out


def read_case(study_dir):
    """The case's drivers.csv per interacting track, H, and the ego's speed if recorded.

    Returns (tracks, threshold_h, ego) where tracks = {track_id: (t, a_c, speed)} holds only the
    vehicles that were interacting at some time (a_c NaN where drivers.csv says -999), and
    ego = (t, speed) or None.
    """
    case = os.path.join(study_dir, "case")
    path = os.path.join(case, "drivers.csv")
    rows = read_csv(path, ["t", "track_id", "speed", "a_c", "interacting"])
    series = {}
    interacting = set()
    for i, r in enumerate(rows):
        line = i + 2
        tid = r["track_id"].strip()
        t = number(r["t"], path, "t", line)
        a_c = number(r["a_c"], path, "a_c", line)
        speed = number(r["speed"], path, "speed", line)
        if a_c == UNDEFINED_AC:
            a_c = math.nan
        if r["interacting"].strip() == "1":
            interacting.add(tid)
        series.setdefault(tid, []).append((t, a_c, speed))
    tracks = {}
    for tid in sorted(interacting, key=lambda s: (len(s), s)):
        pts = sorted(series[tid])
        tracks[tid] = tuple(np.array([p[k] for p in pts]) for k in range(3))

    threshold_h = DEFAULT_H
    scene = os.path.join(case, "scene.json")
    if os.path.isfile(scene):
        try:
            with open(scene) as f:
                doc = json.load(f)
        except (OSError, ValueError) as e:
            raise InputError("%s: cannot read (%s)" % (scene, e))
        if "threshold_h_mps2" in doc:
            try:
                threshold_h = float(doc["threshold_h_mps2"])
            except (TypeError, ValueError):
                raise InputError("%s: threshold_h_mps2 is not a number" % scene)

    ego = None
    ego_path = os.path.join(case, "ego.csv")
    if os.path.isfile(ego_path):
        ego_rows = read_csv(ego_path, ["t", "speed"])
        t = [number(r["t"], ego_path, "t", i + 2) for i, r in enumerate(ego_rows)]
        v = [number(r["speed"], ego_path, "speed", i + 2) for i, r in enumerate(ego_rows)]
        ego = (np.array(t), np.array(v))
    return tracks, threshold_h, ego


# ------------------------------------------------------------------------------------------------
# statistics shown on the figures


def share_above(values, threshold):
    """Fraction of values with |v| > threshold (NaN for no values)."""
    if len(values) == 0:
        return math.nan
    return sum(1 for v in values if abs(v) > threshold) / len(values)


def medians_by_x(xs, ys):
    """(x, median of y) for each distinct x, in increasing x."""
    by = {}
    for x, y in zip(xs, ys):
        by.setdefault(x, []).append(y)
    keys = sorted(by)
    return keys, [float(np.median(by[k])) for k in keys]


def ac_axis_limits(values, threshold_h, bound=AC_AXIS_BOUND, quantiles=AC_AXIS_QUANTILES):
    """(low, high) of Fig. 12's a_c axis [m/s^2]: the robust range of the finite values, with 0
    and H, padded by 8 % (at least 0.1 m/s^2), within +-bound (widened to show H if |H| is
    larger). A few samples of any size do not move it (see AC_AXIS_BOUND)."""
    finite = np.asarray([v for v in values if math.isfinite(v)], dtype=float)
    lo, hi = min(0.0, threshold_h), max(0.0, threshold_h)
    if finite.size:
        q_lo, q_hi = np.percentile(finite, quantiles)
        lo, hi = min(lo, float(q_lo)), max(hi, float(q_hi))
    pad = max(0.08 * (hi - lo), 0.1)
    bound = max(bound, 1.1 * abs(threshold_h))
    return max(-bound, lo - pad), min(bound, hi + pad)


def subsample(values, limit):
    """At most `limit` values, evenly spaced in the given order (deterministic)."""
    if len(values) <= limit:
        return list(values)
    idx = np.linspace(0, len(values) - 1, limit).round().astype(int)
    return [values[i] for i in idx]


# ------------------------------------------------------------------------------------------------
# drawing


def new_figure(width=7.0, height=4.2, rows=1):
    fig, axes = plt.subplots(rows, 1, figsize=(width, height), sharex=rows > 1, squeeze=False)
    return fig, [a[0] for a in axes]


def save(fig, out_dir, name, dpi):
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi, metadata={"Software": None})
    plt.close(fig)
    return path


def positions(groups, planners):
    """x position of each (group, planner) box: groups 1, 2, 3... with planners side by side."""
    width = 0.8 / max(len(planners), 1)
    pos = {}
    for gi, g in enumerate(groups):
        for pi, p in enumerate(planners):
            pos[(g, p)] = gi + 1 + (pi - (len(planners) - 1) / 2.0) * width
    return pos, width


def group_axis(ax, groups, xlabel="oncoming flow group"):
    ax.set_xticks(range(1, len(groups) + 1))
    ax.set_xticklabels(groups)
    ax.set_xlim(0.4, len(groups) + 0.6)
    ax.set_xlabel(xlabel)
    ax.grid(axis="y", alpha=0.3)


def legend(ax, planners, colors):
    """Planner legend in one row above the plot, right of the (left-aligned) title."""
    handles = [
        plt.Line2D([], [], color=colors[p], marker="s", linestyle="", label=planner_label(p))
        for p in planners
    ]
    ax.legend(handles=handles, loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=len(planners),
              fontsize=8, frameon=False, borderaxespad=0.2)


def box_strip_figure(groups_values, title, ylabel, out_dir, name, dpi, hline=None):
    groups = ordered([g for g, _ in groups_values], FLOW_GROUP_ORDER)
    planners = ordered([p for _, p in groups_values], PLANNER_ORDER)
    colors = planner_colors(planners)
    pos, width = positions(groups, planners)
    fig, (ax,) = new_figure()
    rng = np.random.default_rng(12)  # fixed jitter: the same figure every time
    any_values = False
    for (g, p), values in sorted(groups_values.items(), key=lambda kv: pos[kv[0]]):
        x = pos[(g, p)]
        if values:
            any_values = True
            bp = ax.boxplot(
                [values], positions=[x], widths=width * 0.8, showfliers=False, patch_artist=True,
                medianprops={"color": "black"},
            )
            for patch in bp["boxes"]:
                patch.set_facecolor(colors[p])
                patch.set_alpha(0.35)
            shown = subsample(values, MAX_POINTS)
            jitter = rng.uniform(-width * 0.25, width * 0.25, len(shown))
            ax.scatter(x + jitter, shown, s=8, color=colors[p], alpha=0.7, linewidths=0, zorder=3)
        ax.annotate("n=%d" % len(values), (x, 1), xycoords=("data", "axes fraction"),
                    xytext=(0, -3), textcoords="offset points", ha="center", va="top",
                    fontsize=7)
    if hline is not None:
        value, label = hline
        ax.axhline(value, color="0.3", linestyle="--", linewidth=1)
        ax.annotate(label, (0.01, value), xycoords=("axes fraction", "data"),
                    xytext=(0, 3), textcoords="offset points", fontsize=7, color="0.3")
    if not any_values:
        ax.text(0.5, 0.5, "no finite values", transform=ax.transAxes, ha="center")
    group_axis(ax, groups)
    ymin, ymax = ax.get_ylim()
    ax.set_ylim(ymin, ymax + 0.12 * (ymax - ymin))  # room for the counts
    ax.set_ylabel(ylabel)
    ax.set_title(title, loc="left")
    legend(ax, planners, colors)
    return save(fig, out_dir, name, dpi)


def fig13(study_dir, out_dir, dpi):
    path, kept = results_rows(study_dir, "pet_s")
    groups = {}
    for line, r in kept:
        v = number(r["pet_s"], path, "pet_s", line)
        groups.setdefault((r["flow_group"], r["planner"]), [])
        if math.isfinite(v):
            groups[(r["flow_group"], r["planner"])].append(v)
    return box_strip_figure(
        groups, "Fig. 13: post-encroachment time per run", "PET [s]", out_dir, "fig13_pet.png",
        dpi, hline=(SEVERE_PET, "severe conflict: PET < %g s" % SEVERE_PET),
    )


def fig14(study_dir, out_dir, dpi):
    path, kept = results_rows(study_dir, "travel_time_s")
    groups = {}
    for line, r in kept:
        v = number(r["travel_time_s"], path, "travel_time_s", line)
        groups.setdefault((r["flow_group"], r["planner"]), [])
        if math.isfinite(v):
            groups[(r["flow_group"], r["planner"])].append(v)
    return box_strip_figure(
        groups, "Fig. 14: travel time of the turning AV", "travel time [s]", out_dir,
        "fig14_travel_time.png", dpi,
    )


def fig15(study_dir, out_dir, dpi):
    _, rows = samples_of_kind(study_dir, "jerk")
    values = {}
    for planner, group, _, y in rows:
        values.setdefault((group, planner), [])
        if math.isfinite(y):
            values[(group, planner)].append(y)
    groups = ordered([g for g, _ in values], FLOW_GROUP_ORDER)
    planners = ordered([p for _, p in values], PLANNER_ORDER)
    colors = planner_colors(planners)
    pos, width = positions(groups, planners)
    fig, (ax,) = new_figure()
    for (g, p), v in sorted(values.items(), key=lambda kv: pos[kv[0]]):
        x = pos[(g, p)]
        if len(v) >= 2 and float(np.std(v)) > 0.0:
            parts = ax.violinplot([v], positions=[x], widths=width * 0.9, showmedians=True,
                                  showextrema=False)
            for body in parts["bodies"]:
                body.set_facecolor(colors[p])
                body.set_edgecolor(colors[p])
                body.set_alpha(0.45)
            parts["cmedians"].set_color("black")
        elif v:  # one value, or all equal: a kernel density does not exist
            ax.scatter([x] * len(v), v, s=10, color=colors[p])
        share = share_above(v, JERK_THRESHOLD)
        text = "n=%d" % len(v) if not v else "%.1f%%\nn=%d" % (100.0 * share, len(v))
        ax.annotate(text, (x, 1), xycoords=("data", "axes fraction"), xytext=(0, -3),
                    textcoords="offset points", ha="center", va="top", fontsize=7)
    for sign in (1, -1):
        ax.axhline(sign * JERK_THRESHOLD, color="0.3", linestyle="--", linewidth=1)
    if not any(values.values()):
        ax.text(0.5, 0.5, "no jerk samples", transform=ax.transAxes, ha="center")
    group_axis(ax, groups)
    ax.set_ylabel("jerk [m/s$^3$]")
    ax.set_title("Fig. 15: jerk of the turning AV (10 Hz, pooled)\n"
                 "top: share of |jerk| > %g m/s$^3$" % JERK_THRESHOLD, loc="left", fontsize=10)
    ymin, ymax = ax.get_ylim()
    ax.set_ylim(ymin, ymax + 0.25 * (ymax - ymin))  # room for the shares
    legend(ax, planners, colors)
    return save(fig, out_dir, "fig15_jerk.png", dpi)


def fig16(study_dir, out_dir, dpi):
    _, rows = cycle_samples(study_dir)
    planners = ordered([p for p, _, _ in rows], PLANNER_ORDER)
    colors = planner_colors(planners)
    fig, (ax,) = new_figure()
    rng = np.random.default_rng(16)
    offset = {p: (i - (len(planners) - 1) / 2.0) * 0.12 for i, p in enumerate(planners)}
    all_ms = []
    for p in planners:
        pts = [(x, y) for q, x, y in rows if q == p and math.isfinite(x) and math.isfinite(y)]
        if not pts:
            continue
        xs = [x for x, _ in pts]
        ys = [y for _, y in pts]
        all_ms += ys
        shown = subsample(list(range(len(xs))), 4 * MAX_POINTS)
        jitter = rng.uniform(-0.05, 0.05, len(shown))
        ax.scatter([xs[i] + offset[p] + j for i, j in zip(shown, jitter)], [ys[i] for i in shown],
                   s=6, color=colors[p], alpha=0.35, linewidths=0)
        mx, my = medians_by_x(xs, ys)
        ax.plot([x + offset[p] for x in mx], my, color=colors[p], marker="o", markersize=4,
                linewidth=1.8, label="%s median" % planner_label(p))
    positive = [v for v in all_ms if v > 0.0]
    if positive and len(positive) == len(all_ms) and max(positive) / min(positive) > 100.0:
        ax.set_yscale("log")  # planners whose times differ by orders of magnitude
    if not all_ms:
        ax.text(0.5, 0.5, "no cycle samples", transform=ax.transAxes, ha="center")
    else:
        ax.legend(loc="upper left", fontsize=8)
    ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    ax.set_xlabel("oncoming vehicles in the snapshot")
    ax.set_ylabel("planner time per cycle [ms]")
    ax.set_title("Fig. 16: planner computation time per cycle")
    ax.grid(alpha=0.3)
    return save(fig, out_dir, "fig16_cycle_time.png", dpi)


def draw_fig12(tracks, threshold_h, ego):
    """The Fig. 12 figure: (fig, ax_ac, ax_v). a_c within ac_axis_limits, the values beyond it
    as triangles on the axis edge; one legend for both panels, right of the axes."""
    fig, (ax_ac, ax_v) = new_figure(width=8.0, height=6.0, rows=2)
    cmap = plt.get_cmap("tab10")
    all_ac = [a for _, a_c, _ in tracks.values() for a in a_c if math.isfinite(a)]
    lo, hi = ac_axis_limits(all_ac, threshold_h)
    beyond = 0
    for k, (tid, (t, a_c, speed)) in enumerate(tracks.items()):
        color = cmap(k % 10)
        ax_ac.plot(t, a_c, color=color, linewidth=1.4)
        ax_v.plot(t, speed, color=color, linewidth=1.4, label="vehicle %s" % tid)
        with np.errstate(invalid="ignore"):  # NaN (undefined a_c) is neither above nor below
            above, below = a_c > hi, a_c < lo
        for mask, edge, marker in ((above, hi, "^"), (below, lo, "v")):
            if mask.any():
                ax_ac.scatter(t[mask], np.full(int(mask.sum()), edge), marker=marker, s=14,
                              color=color, clip_on=False, zorder=4, linewidths=0)
        beyond += int(above.sum() + below.sum())
    if ego is not None:
        ax_v.plot(ego[0], ego[1], color="black", linewidth=1.6, label="turning AV")
    ax_ac.set_ylim(lo, hi)
    ax_ac.axhline(threshold_h, color="0.3", linestyle="--", linewidth=1)
    ax_ac.annotate("H = %g m/s$^2$" % threshold_h, (0.01, threshold_h),
                   xycoords=("axes fraction", "data"), xytext=(0, 3), textcoords="offset points",
                   fontsize=8, color="0.3")
    if not tracks:
        ax_ac.text(0.5, 0.5, "no vehicle interacted", transform=ax_ac.transAxes, ha="center")
    ax_ac.set_ylabel("cooperative acceleration a$_c$ [m/s$^2$]")
    ax_ac.set_title("Fig. 12: interacting vehicles of the case run")
    ax_v.set_ylabel("speed [m/s]")
    ax_v.set_xlabel("time [s]")
    for ax in (ax_ac, ax_v):
        ax.grid(alpha=0.3)
    handles, _ = ax_v.get_legend_handles_labels()
    if beyond:
        top = max((abs(a) for a in all_ac), default=0.0)
        handles.append(plt.Line2D(
            [], [], color="0.4", marker="^", linestyle="",
            label="a$_c$ beyond the axis:\n%d of %d samples\n(|a$_c$| up to %.3g m/s$^2$)"
                  % (beyond, len(all_ac), top)))
    if handles:  # outside the axes: the curves fill the whole time range
        ax_ac.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8,
                     borderaxespad=0.0, ncol=1 if len(handles) <= 14 else 2)
    return fig, ax_ac, ax_v


def fig12(study_dir, out_dir, dpi):
    tracks, threshold_h, ego = read_case(study_dir)
    fig, _, _ = draw_fig12(tracks, threshold_h, ego)
    return save(fig, out_dir, "fig12_case_cooperation.png", dpi)


DRAW = {"fig12": fig12, "fig13": fig13, "fig14": fig14, "fig15": fig15, "fig16": fig16}


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Writes STUDY_DIR/figures/*.png (paper Figs. 12-16) from a study folder.")
    parser.add_argument("study_dir", metavar="STUDY_DIR")
    parser.add_argument("--only", default=",".join(FIGURES),
                        help="comma-separated figures to draw (default: %(default)s)")
    parser.add_argument("--dpi", type=int, default=150, help="resolution (default: %(default)s)")
    args = parser.parse_args(argv)

    wanted = [f.strip() for f in args.only.split(",") if f.strip()]
    unknown = [f for f in wanted if f not in DRAW]
    if unknown or not wanted:
        parser.error("--only: unknown figure %s (choices: %s)" % (",".join(unknown),
                                                                  ",".join(FIGURES)))
    if args.dpi < 10 or args.dpi > 1200:
        parser.error("--dpi must be in [10, 1200], got %d" % args.dpi)
    if not os.path.isdir(args.study_dir):
        sys.stderr.write("study_figures: error: %s: not a folder\n" % args.study_dir)
        return 2

    matplotlib.rcParams["svg.hashsalt"] = "turnlab"  # deterministic ids, should SVG be written
    matplotlib.rcParams["font.family"] = "DejaVu Sans"
    out_dir = os.path.join(args.study_dir, "figures")
    os.makedirs(out_dir, exist_ok=True)
    try:
        for name in wanted:
            print(DRAW[name](args.study_dir, out_dir, args.dpi))
    except InputError as e:
        sys.stderr.write("study_figures: error: %s\n" % e)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
