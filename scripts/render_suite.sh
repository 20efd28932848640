#!/usr/bin/env bash
# Renders the evaluation suite of one seed, with the sequences on the shared SRTM tile when it
# is present (docs/SIMULATOR.md). Used by evaluation.sh and seeds.sh.
# Usage: scripts/render_suite.sh OUT_DIR SEED
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
vigil="${VIGIL_BUILD_DIR:-$root/build}/host/vigil"
dem="$root/../shared/data/dem/N47E009.hgt"
real=()
if [ -f "$dem" ]; then
  real=(--real-site "$root/examples/pfaender.toml" --real-dem "$dem")
fi
rm -rf "$1"
"$vigil" sim suite --out "$1" --seed "$2" "${real[@]}"
