#!/usr/bin/env bash
# Regenerates the figures of docs/validation.md from a study directory made by
# docs/scripts/run_study.sh docs/scripts/paper-study.txt STUDY_DIR. A figure whose runs
# are missing is skipped. Seeds of one case carry one label and are drawn as their mean.
# Usage: docs/scripts/validation_figures.sh STUDY_DIR
set -euo pipefail
runs=${1:?usage: $0 STUDY_DIR}
here=$(cd "$(dirname "$0")/../.." && pwd)
riser="env -u DISPLAY $here/build/bin/riser"
fig=$here/docs/figures
mkdir -p "$fig"
have() { for r in "$@"; do [ -f "$runs/$r/summary.json" ] || return 1; done; }
at() { for r in "$@"; do echo "$runs/$r"; done; }

if have non-ideal-s1 non-ideal-s2 ideal-s1 ideal-s2 ideal-particles-non-ideal-walls; then
  cases=(non-ideal-s1 non-ideal-s2 ideal-s1 ideal-s2 ideal-particles-non-ideal-walls)
  labels=(--label "non-ideal (e = 0.94, mu = 0.28)" "non-ideal (e = 0.94, mu = 0.28)" "ideal (e = 1, mu = 0)"
          "ideal (e = 1, mu = 0)" "ideal particles, non-ideal walls")
  for h in 0.2 1.8; do
    $riser plot profile $(at "${cases[@]}") "${labels[@]}" --height $h --quantity solids_fraction \
      --title "Solids fraction at $h m from the particle centres, 10-20 s (cf. the paper's Fig. 2)" \
      -o "$fig/fig2-profiles-collisions-$h.png"
  done
  $riser plot axial $(at "${cases[@]}") "${labels[@]}" --title "Axial solids profile, 10-20 s" \
    -o "$fig/axial-collisions.png"
  $riser plot histogram $(at non-ideal-s1 non-ideal-s2 ideal-s1 ideal-s2) "${labels[@]:0:5}" \
    --title "Vertical velocity of clusters touching a wall, 10-20 s" -o "$fig/wall-clusters-collisions.png"
fi
if have non-ideal-s1 non-ideal-s2 u7.5 u10; then
  $riser plot profile $(at non-ideal-s1 non-ideal-s2 u7.5 u10) --label "5 m/s" "5 m/s" "7.5 m/s" "10 m/s" \
    --quantity solids_fraction --title "Non-ideal collisions: solids fraction at 0.2 m (cf. the paper's Fig. 3)" \
    -o "$fig/fig3-profiles-velocity.png"
  $riser plot axial $(at non-ideal-s1 non-ideal-s2 u7.5 u10) --label "5 m/s" "5 m/s" "7.5 m/s" "10 m/s" \
    --title "Axial solids profile" -o "$fig/axial-velocity.png"
fi
if have non-ideal-s1 non-ideal-s2 lift; then
  $riser plot profile $(at non-ideal-s1 non-ideal-s2 lift) --label "without lift" "without lift" \
    "with shear and Magnus lift and fluid torque" --quantity solids_fraction --height 1.8 \
    --title "Non-ideal collisions at 5 m/s: solids fraction at 1.8 m (cf. the paper's Fig. 4)" \
    -o "$fig/fig4-profiles-lift.png"
fi
if have non-ideal-g100 ideal-g100; then
  for h in 0.2 1.0; do
    $riser plot profile $(at non-ideal-g100 ideal-g100) --label "non-ideal, 100 kg/m^2 s" "ideal, 100 kg/m^2 s" \
      --quantity solids_fraction --height $h --title "Four times the paper's flux: solids fraction at $h m, 10-20 s" \
      -o "$fig/dense-profiles-$h.png"
  done
  $riser plot histogram $(at non-ideal-g100 ideal-g100) --label "non-ideal, 100 kg/m^2 s" "ideal, 100 kg/m^2 s" \
    --title "Four times the paper's flux: vertical velocity of wall clusters" -o "$fig/dense-wall-clusters.png"
  for r in non-ideal-g100 ideal-g100; do
    $riser plot snapshot "$runs/$r" --index 40 --size 1280x720 --zoom-at 1.0 -o "$fig/fig1-snapshot-$r.png"
  done
fi
if have non-ideal-8x200 non-ideal-s1 non-ideal-s2 non-ideal-32x800 ideal-s1 ideal-s2 ideal-32x800; then
  # The profile from the particle centres, which no gas grid smooths: how the walls' deficit
  # at 0.2 m shrinks as the cells get finer, alike for both collision settings.
  $riser plot profile $(at non-ideal-8x200 non-ideal-s1 non-ideal-s2 non-ideal-32x800 ideal-s1 ideal-s2 ideal-32x800) \
    --label "non-ideal, 8 x 200 cells" "non-ideal, 16 x 400" "non-ideal, 16 x 400" "non-ideal, 32 x 800" \
      "ideal, 16 x 400" "ideal, 16 x 400" "ideal, 32 x 800" \
    --quantity solids_fraction --title "Solids fraction at 0.2 m on three gas grids, 10-20 s" \
    -o "$fig/grid-profiles-0.2.png"
fi
for r in non-ideal-s1 ideal-s1; do
  [ -f "$runs/$r/particles_00040.csv" ] || continue
  $riser plot snapshot "$runs/$r" --index 40 --size 1280x720 --zoom-at 1.8 -o "$fig/fig1-snapshot-$r.png"
done
echo "figures in $fig"
