#!/usr/bin/env bash
# Regenerates the figures of docs/validation.md from the runs' output directories.
# Usage: docs/scripts/validation_figures.sh RUNS_DIR   (RUNS_DIR/riser-non-ideal, ...)
# The runs: for p in riser-non-ideal riser-ideal riser-ideal-particles-non-ideal-walls \
#   riser-non-ideal-lift riser-non-ideal-7.5 riser-non-ideal-10; do
#   build/bin/riser run presets/$p.toml --out RUNS_DIR/$p -q \
#     --set output.particles_interval=0.5 --set output.gas_interval=0.5; done
set -euo pipefail
runs=${1:?usage: $0 RUNS_DIR}
here=$(cd "$(dirname "$0")/../.." && pwd)
riser="env -u DISPLAY $here/build/bin/riser"
fig=$here/docs/figures
mkdir -p "$fig"
have() { for r in "$@"; do [ -f "$runs/$r/profile_0.200m.csv" ] || return 1; done; }

if have riser-non-ideal riser-ideal riser-ideal-particles-non-ideal-walls; then
  $riser plot profile "$runs/riser-non-ideal" "$runs/riser-ideal" "$runs/riser-ideal-particles-non-ideal-walls" \
    --label "non-ideal (e = 0.94, mu = 0.28)" --label "ideal (e = 1, mu = 0)" --label "ideal particles, non-ideal walls" \
    --title "Solids fraction at 0.2 m, averaged over 10-20 s (cf. the paper's Fig. 2)" -o "$fig/fig2-profiles-collisions.png"
  $riser plot axial "$runs/riser-non-ideal" "$runs/riser-ideal" "$runs/riser-ideal-particles-non-ideal-walls" \
    --label "non-ideal" --label "ideal" --label "ideal particles, non-ideal walls" \
    --title "Axial solids profile, averaged over 10-20 s" -o "$fig/axial-collisions.png"
  $riser plot timeseries "$runs/riser-non-ideal" "$runs/riser-ideal" "$runs/riser-ideal-particles-non-ideal-walls" \
    --label "non-ideal" --label "ideal" --label "ideal particles, non-ideal walls" --right none \
    --title "Solids hold-up (kg per m of slab depth)" -o "$fig/holdup-collisions.png"
  $riser plot timeseries "$runs/riser-non-ideal" "$runs/riser-ideal" "$runs/riser-ideal-particles-non-ideal-walls" \
    --label "non-ideal" --label "ideal" --label "ideal particles, non-ideal walls" --left pressure_drop_pa --right none \
    --title "Pressure drop between 0.1 and 1.9 m (Pa)" -o "$fig/pressure-collisions.png"
fi
if have riser-non-ideal riser-non-ideal-7.5 riser-non-ideal-10; then
  $riser plot profile "$runs/riser-non-ideal" "$runs/riser-non-ideal-7.5" "$runs/riser-non-ideal-10" \
    --label "5 m/s" --label "7.5 m/s" --label "10 m/s" \
    --title "Non-ideal collisions: solids fraction at 0.2 m (cf. the paper's Fig. 3)" -o "$fig/fig3-profiles-velocity.png"
  $riser plot axial "$runs/riser-non-ideal" "$runs/riser-non-ideal-7.5" "$runs/riser-non-ideal-10" \
    --label "5 m/s" --label "7.5 m/s" --label "10 m/s" --title "Axial solids profile" -o "$fig/axial-velocity.png"
fi
if have riser-non-ideal riser-non-ideal-lift; then
  $riser plot profile "$runs/riser-non-ideal" "$runs/riser-non-ideal-lift" --label "without lift" \
    --label "with shear and Magnus lift and fluid torque" \
    --title "Non-ideal collisions at 5 m/s: solids fraction at 0.2 m (cf. the paper's Fig. 4)" -o "$fig/fig4-profiles-lift.png"
fi
for r in riser-non-ideal riser-ideal; do
  [ -f "$runs/$r/particles_00040.csv" ] || continue
  $riser plot snapshot "$runs/$r" --index 40 --size 1280x720 -o "$fig/fig1-snapshot-$r.png"
  $riser plot snapshot "$runs/$r" --index 40 --size 1280x720 --zoom-at 1.8 -o "$fig/fig1-snapshot-$r-top.png"
done
echo "figures in $fig"
