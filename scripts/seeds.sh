#!/usr/bin/env bash
# The comparison over several suite seeds (docs/EVALUATION.md, "Over seeds 1-4"): renders the
# suites of seeds 1-4 (with the sequences on the shared SRTM tile when it is present), scores
# the three methods standard and adaptive on each seed, and on the four pooled.
# Usage: scripts/seeds.sh [OUT_DIR] [SEEDS...]      (about 25 minutes on 2 cores)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
vigil="${VIGIL_BUILD_DIR:-$root/build}/host/vigil"
out="${1:-$root/out/seeds}"
shift || true
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3 4)
pooled=()
for seed in "${seeds[@]}"; do
  rm -rf "$out/report$seed"
  "$root/scripts/render_suite.sh" "$out/seed$seed" "$seed"
  "$vigil" eval --dataset "$out/seed$seed" --method all --variant both --out "$out/report$seed"
  pooled+=(--dataset "$out/seed$seed")
done
rm -rf "$out/pooled"
"$vigil" eval "${pooled[@]}" --method all --variant both --out "$out/pooled"
echo "tables: $out/reportN/tables.md for seeds ${seeds[*]}; pooled: $out/pooled/tables.md"
