#!/usr/bin/env bash
# Quick start, command 1: the main job on the built-in default.
# Installs what is missing, builds, generates the synthetic demo terrain and its GIS sample,
# builds the maps of the demo site's presets, computes the day's fire weather and every preset's
# fire risk index, prints the summaries and writes preview images to out/demo/; then simulates a
# small suite and evaluates the three methods, standard and adaptive, on it.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
vigil="${VIGIL_BUILD_DIR:-$root/build}/host/vigil"
out="$root/out/demo"
mkdir -p "$out"
rm -f "$out/maps.db" "$out/maps.db-wal" "$out/maps.db-shm"

"$vigil" terrain generate --out "$out/terrain.tif" --seed 1
"$vigil" maps build --site "$out/terrain.site.toml" --dem "$out/terrain.tif" --out "$out/maps.db"
echo "fire weather of the sample month (last days):"
"$vigil" risk fwi --weather "$out/terrain.weather.csv" | tail -n 3
"$vigil" risk build --db "$out/maps.db" --layers "$out/terrain.layers.toml" --weather "$out/terrain.weather.csv"
for preset in p01 p02 p03; do
  for layer in distance coverage class fri; do
    "$vigil" maps export --db "$out/maps.db" --camera cam0 --preset "$preset" --layer "$layer" \
      --out "$out/$preset-$layer.png" >/dev/null
  done
done
echo "one pixel of cam0/p02:"
"$vigil" maps query --db "$out/maps.db" --camera cam0 --preset p02 --pixel 600,500
echo "previews: $out/p0{1,2,3}-{distance,coverage,class,fri}.png"
echo "a small simulated suite (the full one: vigil sim suite --out DIR) and the three methods on it:"
rm -rf "$out/suite" "$out/report"
"$vigil" sim suite --out "$out/suite" --sequences 6 --smoke-sequences 4 --frames 60 --terrain-size 1000
"$vigil" eval --dataset "$out/suite" --method all --variant both --out "$out/report"
awk '/^## Table 2/ { on = 1 } /^## Time/ { on = 0 } on' "$out/report/tables.md"
