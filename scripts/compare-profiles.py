#!/usr/bin/env python3
"""Compares two time-averaged profiles (profile_*.csv of `riser run`) point by point.

Usage: scripts/compare-profiles.py REFERENCE.csv OTHER.csv

Works on the lateral profiles (x_m) and the axial one (axial_profile.csv, y_m) alike.

For every lateral position prints both solids fractions, their batch-means standard errors
and z = |a - b| / sqrt(se_a^2 + se_b^2); a speed-up "does not change the profile beyond its
error bars" when every |z| stays within 2 (about 1 point in 20 exceeds 2 by chance alone).
Exits 1 if a point exceeds 3, or the files do not match point for point.
"""
import csv
import math
import sys


def read(path):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith('#'))]
    header, data = rows[0], rows[1:]
    ix, iphi, ise = 0, header.index('solids_fraction'), header.index('standard_error')
    return [(float(r[ix]), float(r[iphi]), float(r[ise])) for r in data]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a, b = read(sys.argv[1]), read(sys.argv[2])
    if len(a) != len(b) or any(abs(p[0] - q[0]) > 1e-12 for p, q in zip(a, b)):
        sys.exit('compare-profiles: the two profiles are not on the same positions')
    worst = 0.0
    print(f"{'position':>8} {'reference':>11} {'se':>9} {'other':>11} {'se':>9} {'z':>6}")
    for (x, pa, sa), (_, pb, sb) in zip(a, b):
        se = math.hypot(sa, sb)
        z = abs(pa - pb) / se if se > 0 else (0.0 if pa == pb else math.inf)
        worst = max(worst, z)
        print(f'{x:8.4f} {pa:11.5f} {sa:9.5f} {pb:11.5f} {sb:9.5f} {z:6.2f}')
    within2 = sum(1 for (x, pa, sa), (_, pb, sb) in zip(a, b) if abs(pa - pb) <= 2 * math.hypot(sa, sb))
    print(f'largest z {worst:.2f}; {within2} of {len(a)} points within 2 combined standard errors')
    sys.exit(1 if worst > 3 else 0)


if __name__ == '__main__':
    main()
