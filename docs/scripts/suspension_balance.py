#!/usr/bin/env python3
"""Pressure balance of a suspension (MODEL.md 9): the mean pressure drop of a run with
particles minus that of the same gas without them, over the weight of the solids per unit
slab area. Standard library only.

Usage: docs/scripts/suspension_balance.py WITH_DIR WITHOUT_DIR [t_from_s]
"""
import csv
import json
import sys

t_from = float(sys.argv[3]) if len(sys.argv) > 3 else 0.5

def load(d):
    rows = [r for r in csv.DictReader(open(f"{d}/timeseries.csv")) if float(r["time_s"]) >= t_from]
    return rows, json.load(open(f"{d}/summary.json"))

with_rows, with_summary = load(sys.argv[1])
without_rows, _ = load(sys.argv[2])
dp0 = sum(float(r["pressure_drop_pa"]) for r in without_rows) / len(without_rows)
dp = [float(r["pressure_drop_pa"]) - dp0 for r in with_rows]
# hold-up per slab depth (kg/m) times g over the width: the weight per unit slab area.
width = 0.02
w = [(float(r["solids_holdup_kg_m"])) * 9.81 / width for r in with_rows]
k = max(1, len(dp) // 5)
batches = [sum(dp[i * k:(i + 1) * k]) / sum(w[i * k:(i + 1) * k]) for i in range(len(dp) // k)]
mean = sum(dp) / sum(w)
spread = (sum((b - mean) ** 2 for b in batches) / max(1, len(batches) - 1)) ** 0.5 / len(batches) ** 0.5
print(f"dp/weight = {mean:.4f} +- {spread:.4f} (batch means); wall {with_summary['wall_time_s']:.2f} s")
