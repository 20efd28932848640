#!/usr/bin/env bash
# Reproduces docs/EVALUATION.md: the standard suite (seed 1, with the sequences on the shared SRTM
# tile when it is present), the three methods standard and adaptive, and the ablation.
# Usage: scripts/evaluation.sh [OUT_DIR] [SEED]      (about 15 minutes on 2 cores)
# The parameter sweep that chose the standard variants' parameters, pooled over seeds 1-4:
# scripts/seeds.sh S, then scripts/sweep.sh S/seed1 OUT S/seed2 S/seed3 S/seed4
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
vigil="${VIGIL_BUILD_DIR:-$root/build}/host/vigil"
out="${1:-$root/out/evaluation}"
seed="${2:-1}"
rm -rf "$out/report" "$out/ablation" "$out/floor"
"$root/scripts/render_suite.sh" "$out/suite" "$seed"
"$vigil" eval --dataset "$out/suite" --method all --variant both --out "$out/report"
# Each adaptation alone (variants only-<adaptation>), in a report of its own.
for method in m1 m2 m3; do
  "$vigil" eval --dataset "$out/suite" --method "$method" --variant adaptive --ablation \
    --out "$out/ablation/$method"
done
"$vigil" eval --dataset "$out/suite" --method floor --out "$out/floor"
echo "tables: $out/report/tables.md, $out/ablation/m{1,2,3}/tables.md;" \
  "graphs: $out/report/observer_{cd,fa,mcc}.png"
