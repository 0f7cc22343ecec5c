#!/usr/bin/env bash
# Re-makes the data and plots of docs/accuracy-vs-time.md (about 12 minutes on 2 cores).
#   docs/make_accuracy_study.sh [RESOLUTIONS]   default "0.01,0.005,0.0025,0.00125" (d_s/Δx 4..32)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
RES=${1:-0.01,0.005,0.0025,0.00125}
build/bin/fictio sweep cases/fixed_sphere_ideal.toml \
  --vary grid.cell_size="$RES" \
  --vary fpm.d_fic_over_dp=1,0.5,0.3333333333,0.1 \
  --vary gas.superficial_velocity=1.127,0.00376 \
  --set output.fields=false --threads 2 --jobs 1 --out docs/data/resolution_sweep
# §8.1 conditions on the ideal bed: bed 0.15 m deep, sphere at z = 0.075 m, d_fic = d_p/3
build/bin/fictio sweep cases/fixed_sphere_ideal.toml \
  --vary fpm.beta_inside_factor=10,100,1000,10000,100000 \
  --set bed.height=0.15 --set sphere.position=[0.075,0.075,0.075] \
  --set fpm.d_fic_over_dp=0.3333333333 --set gas.superficial_velocity=1.13 \
  --set output.fields=false --threads 2 --jobs 1 --out docs/data/beta_sweep
/usr/bin/python3 tools/plot_accuracy.py docs/data/resolution_sweep docs/data/beta_sweep docs
