#!/usr/bin/env python3
"""Compares a granular-gas run with Haff's law (MODEL.md 9), using only the standard library.

Usage: docs/scripts/haff_table.py OUT_DIR [e] [diameter_m] [density_kg_m3] [box_side_m]
OUT_DIR holds timeseries.csv and summary.json of `riser run presets/granular-gas.toml`.
"""
import csv
import json
import math
import sys

out = sys.argv[1]
e = float(sys.argv[2]) if len(sys.argv) > 2 else 0.9
d = float(sys.argv[3]) if len(sys.argv) > 3 else 5.0e-4
rho = float(sys.argv[4]) if len(sys.argv) > 4 else 2620.0
side = float(sys.argv[5]) if len(sys.argv) > 5 else 0.0886

rows = list(csv.DictReader(open(f"{out}/timeseries.csv")))
n = int(rows[0]["particles"])
m = rho * math.pi * d**3 / 6.0
nd = n / side**2
nu = nd * math.pi * d * d / 4.0
g2 = (1.0 - 7.0 * nu / 16.0) / (1.0 - nu) ** 2
t_ke0 = float(rows[0]["kinetic_translational_j"]) / n
omega0 = 2.0 * d * nd * g2 * math.sqrt(math.pi * t_ke0 / m)
t0 = 4.0 / ((1.0 - e * e) * omega0)
print(f"N = {n}, area fraction = {nu:.4f}, omega0 = {omega0:.1f} 1/s, t0 = {t0 * 1e3:.2f} ms")
print("| t / t0 | T / T0 measured | Haff | ratio |")
print("|---:|---:|---:|---:|")
for target in (0.5, 1, 2, 3, 5, 8):
    row = min(rows, key=lambda r: abs(float(r["time_s"]) - target * t0))
    t = float(row["time_s"])
    measured = float(row["kinetic_translational_j"]) / n / t_ke0
    haff = 1.0 / (1.0 + t / t0) ** 2
    print(f"| {t / t0:.2f} | {measured:.4f} | {haff:.4f} | {measured / haff:.3f} |")
summary = json.load(open(f"{out}/summary.json"))
print(f"collisions: {summary['collisions_pp']}, wall time {summary['wall_time_s']:.3f} s")
