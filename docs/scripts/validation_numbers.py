#!/usr/bin/env python3
"""The numbers of docs/validation.md from the output directories of the riser runs.

Usage: docs/scripts/validation_numbers.py RUN_DIR...

For each run, over the second half (10-20 s of a 20 s run): the mean hold-up and pressure
drop (timeseries.csv), the pressure drop against the weight of the solids between the
probes, the wall-to-core ratio of the lateral profile at 0.2 m (profile_0.200m.csv), the
same ratio at 1.0 and 1.8 m from the gas snapshots (gas_NNNNN.csv, every 0.5 s), and the
vertical velocities of clusters touching a wall (clusters.csv).
Only the standard library, so that it runs anywhere.
"""
import csv
import glob
import json
import math
import os
import sys


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def mean_se(values, batches=10):
    """Mean and batch-means standard error."""
    n = len(values) // batches
    if n == 0:
        return float("nan"), float("nan")
    means = [sum(values[k * n:(k + 1) * n]) / n for k in range(batches)]
    m = sum(means) / batches
    var = sum((x - m) ** 2 for x in means) / (batches - 1)
    return m, math.sqrt(var / batches)


def wall_core(profile):
    """Mean of the two wall columns over the mean of the middle half."""
    n = len(profile)
    walls = (profile[0] + profile[-1]) / 2
    core = sum(profile[n // 4: n - n // 4]) / (n - 2 * (n // 4))
    return walls / core if core > 0 else float("nan")


def snapshot_profile(run, y, t_from):
    files = sorted(glob.glob(os.path.join(run, "gas_*.csv")))
    acc, count = None, 0
    for k, f in enumerate(files):
        t = 0.5 * k
        with open(f) as fh:
            first = fh.readline()
        if first.startswith("# t ="):
            t = float(first.split("=")[1].split()[0])
        if t < t_from:
            continue
        data = rows(f)
        dy = float(data[len(data) // 2]["y"]) * 2 / (2 * int(data[len(data) // 2]["j"]) + 1)
        j = int(y / dy)
        line = [1 - float(r["eps"]) for r in data if int(r["j"]) == j]
        acc = line if acc is None else [a + b for a, b in zip(acc, line)]
        count += 1
    return ([a / count for a in acc], count) if count else (None, 0)


def main(runs):
    print("| run | particles at 20 s | hold-up (kg/m) | dp 0.1-1.9 m (Pa) | weight g h/W (Pa) | wall/core at 0.2 m | at 1.0 m | at 1.8 m | wall clusters: mean v (m/s), share falling |")
    print("|---|---|---|---|---|---|---|---|---|")
    for run in runs:
        s = json.load(open(os.path.join(run, "summary.json")))
        end = s["sim_time_s"]
        ts = [r for r in rows(os.path.join(run, "timeseries.csv")) if float(r["time_s"]) >= end / 2]
        holdup, holdup_se = mean_se([float(r["solids_holdup_kg_m"]) for r in ts])
        dp, dp_se = mean_se([float(r["pressure_drop_pa"]) for r in ts])
        # The weight of all the solids per unit slab area (the hold-up is per unit depth).
        weight = holdup * 9.81 / 0.08
        prof = rows(os.path.join(run, "profile_0.200m.csv"))
        p02 = [float(r["solids_fraction"]) for r in prof]
        ratios = []
        for y in (1.0, 1.8):
            full = os.path.join(run, f"profile_{y:.3f}m.csv")
            if os.path.exists(full):
                ratios.append(f"{wall_core([float(r['solids_fraction']) for r in rows(full)]):.2f}")
                continue
            p, n = snapshot_profile(run, y, end / 2)
            ratios.append(f"{wall_core(p):.2f} ({n} snapshots)" if p else "-")
        cl = rows(os.path.join(run, "clusters.csv"))
        wall = [float(r["vertical_velocity_m_s"]) for r in cl if r["at_wall"] == "1" and float(r["solids_mass_kg"]) > 0]
        v = f"{sum(wall) / len(wall):+.2f}, {sum(1 for x in wall if x < 0) / len(wall):.0%} of {len(wall)}" if wall else "-"
        print(f"| {s['title']} | {s['particles']} | {holdup:.3f} ± {holdup_se:.3f} | {dp:.0f} ± {dp_se:.0f} | "
              f"{weight:.0f} | {wall_core(p02):.2f} | {ratios[0]} | {ratios[1]} | {v} |")


if __name__ == "__main__":
    main(sys.argv[1:])
