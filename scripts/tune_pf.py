#!/usr/bin/env python3
"""Grid search of the potential-field (PF) baseline's parameters (docs/potential-field.md).

Runs `turnlab run` on the held-out tuning scenarios (assets/scenarios/tuning/*.yaml) for seeds
9001-9020 with every combination of the grid below, and scores each combination:
  1. collisions (fewer is better),
  2. runs with a severe conflict, PET < 1 s (fewer is better),
  3. timeouts (fewer is better),
  4. mean travel time over the completed runs (lower is better).
PET per run is computed from tracks.csv as docs/design.md "Metrics" defines it, on a 0.25 m grid:
for each oncoming vehicle, the least time between one road user leaving a cell and the other
entering it over the cells both footprints covered; the run's PET is the minimum over vehicles.

Usage (from the repository root, after building turnlab):
  scripts/tune_pf.py --turnlab build-drive/app/turnlab --jobs 2 --out /tmp/pf_tune --stage 1
  scripts/tune_pf.py --turnlab build-drive/app/turnlab --jobs 2 --out /tmp/pf_tune --stage 2
Writes OUT/results_stage<N>.csv (one row per combination) and prints the table in Markdown, best first.
Only the standard library: anyone can rerun it.
"""

import argparse
import concurrent.futures
import csv
import itertools
import json
import math
import os
import subprocess
import sys

SCENARIOS = [
    "assets/scenarios/tuning/flow_500.yaml",
    "assets/scenarios/tuning/flow_1000.yaml",
    "assets/scenarios/tuning/flow_1400.yaml",
]
SEEDS = list(range(9001, 9021))

# the grid: A, sigma_0, k_v, m, w_v, w_j (planner.pf.* of docs/scenario-format.md). Only the ratios
# A : w_v : w_j matter, so w_v is held and A varied; stage 2 varies m and w_j around the best
# (A, sigma_0, k_v) of stage 1 (docs/potential-field.md has both tables).
BEST1 = {"amplitude": 8.0, "sigma0_m": 6.0, "k_v_s": 0.6, "margin_m": 0.5, "w_v": 0.02,
         "w_j": 0.05}
GRIDS = {
    1: {
        "amplitude": [4.0, 8.0],
        "sigma0_m": [6.0, 9.0, 12.0],
        "k_v_s": [0.3, 0.6],
        "margin_m": [0.5],
        "w_v": [0.02],
        "w_j": [0.05],
    },
    # stage 2: one at a time, m, w_v and w_j moved from the best (A, sigma_0, k_v) of stage 1
    2: [
        dict(BEST1, margin_m=1.0),
        dict(BEST1, w_v=0.05),
        dict(BEST1, w_j=0.01),
        dict(BEST1, w_j=0.2),
    ],
}

CELL = 0.25  # [m] PET grid
BOX = 16.0   # [m] half size of the region scored (the intersection box and its edges)
PET_HORIZON = 8.0  # [s] PETs above this are "no conflict" (docs/design.md, "Ego vehicle")


def footprint_cells(x, y, yaw, length, width):
    """Grid cells (i, j) whose centres lie inside the footprint centred at (x, y)."""
    c, s = math.cos(yaw), math.sin(yaw)
    r = 0.5 * math.hypot(length, width)
    cells = []
    i0, i1 = int(math.floor((x - r) / CELL)), int(math.ceil((x + r) / CELL))
    j0, j1 = int(math.floor((y - r) / CELL)), int(math.ceil((y + r) / CELL))
    for i in range(i0, i1 + 1):
        px = (i + 0.5) * CELL
        if abs(px) > BOX:
            continue
        for j in range(j0, j1 + 1):
            py = (j + 0.5) * CELL
            if abs(py) > BOX:
                continue
            dx, dy = px - x, py - y
            if abs(dx * c + dy * s) <= length / 2 and abs(-dx * s + dy * c) <= width / 2:
                cells.append((i, j))
    return cells


def run_pet(tracks_csv):
    """Minimum PET [s] over the oncoming vehicles of one run (inf: no conflict within 8 s)."""
    occupancy = {}  # track id -> {cell: [first t, last t]}
    with open(tracks_csv) as f:
        for row in csv.DictReader(f):
            tid = int(row["track_id"])
            t = float(row["timestamp_ms"]) / 1000.0
            cells = footprint_cells(float(row["x"]), float(row["y"]), float(row["psi_rad"]),
                                    float(row["length"]), float(row["width"]))
            occ = occupancy.setdefault(tid, {})
            for cell in cells:
                span = occ.get(cell)
                if span is None:
                    occ[cell] = [t, t]
                else:
                    span[1] = t
    ego = occupancy.pop(max(occupancy), {})  # the ego is the last track
    best = math.inf
    for occ in occupancy.values():
        for cell, (v_in, v_out) in occ.items():
            e = ego.get(cell)
            if e is None:
                continue
            e_in, e_out = e
            if v_in > e_out:
                pet = v_in - e_out
            elif e_in > v_out:
                pet = e_in - v_out
            else:
                pet = 0.0
            best = min(best, pet)
    return best if best <= PET_HORIZON else math.inf


def scenario_text(path, params):
    """The tuning scenario with planner.pf set to `params`."""
    with open(path) as f:
        text = f.read()
    marker = "  name: pf\n"
    if marker not in text or "\n  pf:" in text:
        sys.exit(f"{path}: expected a planner section with '  name: pf' and no pf section")
    lines = "".join(f"    {k}: {v}\n" for k, v in params.items())
    return text.replace(marker, marker + "  pf:\n" + lines)


def one_run(turnlab, scenario_file, seed, out):
    summary = os.path.join(out, "summary.json")
    if not os.path.exists(summary):
        subprocess.run([turnlab, "run", scenario_file, "--seed", str(seed), "--out", out],
                       check=True, stdout=subprocess.DEVNULL)
    with open(summary) as f:
        s = json.load(f)
    pet = run_pet(os.path.join(out, "tracks.csv"))
    tt = s["ego"]["travel_time_s"] if s["ego"]["crossed"] else None
    return s["status"], tt, pet


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--turnlab", default="build-drive/app/turnlab")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="/tmp/pf_tune")
    ap.add_argument("--stage", type=int, choices=sorted(GRIDS), default=1)
    args = ap.parse_args()
    turnlab = os.path.abspath(args.turnlab)
    grid = GRIDS[args.stage]
    if isinstance(grid, dict):  # the full product
        names = list(grid)
        combos = [dict(zip(names, values)) for values in itertools.product(*grid.values())]
    else:  # a list of combinations
        names = list(grid[0])
        combos = grid
    os.makedirs(args.out, exist_ok=True)
    rows = []
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        for n, params in enumerate(combos):
            tag = "_".join(f"{params[k]:g}" for k in names)
            folder = os.path.join(args.out, tag)
            os.makedirs(folder, exist_ok=True)
            jobs = []
            for scen in SCENARIOS:
                base = os.path.splitext(os.path.basename(scen))[0]
                scen_file = os.path.join(folder, base + ".yaml")
                with open(scen_file, "w") as f:
                    f.write(scenario_text(scen, params))
                for seed in SEEDS:
                    out = os.path.join(folder, f"{base}_{seed}")
                    jobs.append(pool.submit(one_run, turnlab, scen_file, seed, out))
            results = [j.result() for j in jobs]
            collisions = sum(1 for st, _, _ in results if st == "collision")
            timeouts = sum(1 for st, _, _ in results if st == "timeout")
            severe = sum(1 for _, _, pet in results if pet < 1.0)
            tts = [tt for st, tt, _ in results if st == "completed" and tt is not None]
            pets = [pet for _, _, pet in results if math.isfinite(pet)]
            row = dict(params)
            row.update({
                "runs": len(results),
                "collisions": collisions,
                "pet_lt_1s": severe,
                "timeouts": timeouts,
                "mean_travel_time_s": round(sum(tts) / len(tts), 3) if tts else math.inf,
                "min_pet_s": round(min(pets), 2) if pets else math.inf,
                "mean_pet_s": round(sum(pets) / len(pets), 2) if pets else math.inf,
            })
            rows.append(row)
            print(f"[{n + 1}/{len(combos)}] {tag}: {collisions} collisions, {severe} PET<1s, "
                  f"{timeouts} timeouts, mean TT {row['mean_travel_time_s']} s", flush=True)
    rows.sort(key=lambda r: (r["collisions"], r["pet_lt_1s"], r["timeouts"],
                             r["mean_travel_time_s"]))
    with open(os.path.join(args.out, f"results_stage{args.stage}.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    cols = list(rows[0])
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for r in rows:
        print("| " + " | ".join(f"{r[c]:g}" if isinstance(r[c], float) else str(r[c])
                                for c in cols) + " |")


if __name__ == "__main__":
    main()
