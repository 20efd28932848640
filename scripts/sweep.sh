#!/usr/bin/env bash
# The documented parameter sweep of the standard variants (docs/EVALUATION.md): for each method,
# a grid over its sensitivity parameters, scored on a suite by global MCC; prints the table and
# the best setting per method. Usage: scripts/sweep.sh SUITE_DIR OUT_DIR [MORE_SUITE_DIR ...]
# With more suites every setting is scored on all of them pooled (one `vigil eval` with a
# --dataset each), so a parameter is not chosen on a suite where it raises no false alarm.
# SWEEP_METHODS (default "m1 m3 m2") picks the grids to run.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
vigil="${VIGIL_BUILD_DIR:-$root/build}/host/vigil"
if [ $# -lt 2 ]; then
  echo "usage: scripts/sweep.sh SUITE_DIR OUT_DIR [MORE_SUITE_DIR ...]" >&2
  exit 2
fi
datasets=(--dataset "$1")
out="$2"
shift 2
for more in "$@"; do datasets+=(--dataset "$more"); done
methods="${SWEEP_METHODS:-m1 m3 m2}"
mkdir -p "$out"
table="$out/sweep.csv"
echo "method,setting,cd,fa,mcc" >"$table"

# A row labelled "mN (comparison)" is scored but not a candidate: the best-per-method below
# groups rows by that label (COMPARE=1 run ...).
run() {  # method, then NAME=VALUE settings
  local method="$1"
  shift
  local label="${LABEL:-$method}"
  [ "${COMPARE:-0}" = 1 ] && label="$label (comparison)"
  local name="$method"
  local sets=()
  for s in "$@"; do
    sets+=(--set "$s")
    name="$name-$s"
  done
  "$vigil" eval "${datasets[@]}" --method "$method" --variant standard "${sets[@]}" \
    --out "$out/$name" >/dev/null
  python3 - "$out/$name/summary.json" "$label" "$*" >>"$table" <<'PY'
import json, sys
g = json.load(open(sys.argv[1]))["runs"][0]["global"]
print(f'{sys.argv[2]},{sys.argv[3]},{g["cd"]:.3f},{g["fa"]:.3f},{g["mcc"]:.3f}')
PY
  rm -rf "${out:?}/$name"  # keep the table, not the masks
}

# Method 1: the frames that confirm its vote (a first pass showed vote_min = 5 far worse than 4
# at any confirmation) and the upper bound of its wavelet energy ratio. Method 3: the frames
# that confirm, the share of pixels of smoke colour and the bound of its texture ratio.
# Method 2: the blue rise over its reference. The texture bounds stop below 2 (our choice): a
# bound that lets a region's texture double no longer tests the clue (docs/EVALUATION.md);
# bounds above it are scored for comparison only.
sweeps() { [[ " $methods " == *" $1 "* ]]; }
if sweeps m1; then
  for n in 3 6 9; do
    for e in 0.9 1.1 1.4 1.8; do run m1 "confirm_frames=$n" "energy_ratio_high=$e"; done
  done
  COMPARE=1 run m1 confirm_frames=6 energy_ratio_high=2.5
fi
if sweeps m3; then
  for n in 2 5 8; do
    for share in 0.05 0.1 0.2 0.3; do
      for e in 0.9 1.1 1.4; do
        run m3 "confirm_frames=$n" "colour_fraction_min=$share" "energy_ratio_max=$e"
      done
    done
  done
fi
if sweeps m2; then
  for b in 3 4 6 8; do run m2 "blue_rise=$b"; done
fi
# Method 3's slow motion, at the settings above: the weight of the running mean of its input
# (0 = the frames themselves) and the floor of the Collins threshold (grey levels).
if sweeps m3; then
  for a in 0 0.5 0.7 0.8; do
    for t in 2 2.5 3; do run m3 "input_alpha=$a" "t_min=$t"; done
  done
  # One step beyond each edge the grids above chose, at their choice (twelfth pass, pooled over
  # seeds 1-4: the confirmation, colour share, energy bound and floor all lay on an edge); and,
  # for comparison, texture bounds above 2, up to the bound taken away (100: no region's texture
  # rises that much).
  for s in confirm_frames=1 confirm_frames=3 colour_fraction_min=0.02 energy_ratio_max=1.8 \
    t_min=1.5; do
    run m3 "$s"
  done
  for e in 2.5 4 100; do COMPARE=1 run m3 "energy_ratio_max=$e"; done
  # The thin-change test (fifteenth pass), a grid of its own: off; the limit on its threshold's
  # rise at a 7-px box; the box at the best limit, 9-21 px (to 13 px until the twenty-third
  # pass). For comparison: the rise limit on the first test's threshold instead (rise_max), with
  # the thin-change test off.
  export LABEL="m3 thin-change"
  run m3 thin_width_px=0
  for r in 1.1 1.25 1.5 2; do run m3 thin_width_px=7 "thin_rise_max=$r"; done
  for w in 9 11 13 15 17 19 21; do run m3 "thin_width_px=$w" thin_rise_max=1.25; done
  for r in 2 2.5; do COMPARE=1 run m3 thin_width_px=0 "rise_max=$r"; done
  # The surround test (sixteenth pass), a grid of its own: off, then the share of the region's
  # lift that the ring around it may change by.
  export LABEL="m3 surround"
  for r in 0 0.1 0.15 0.2 0.3 0.5; do run m3 "surround_lift_ratio_max=$r"; done
  # The scatter rule (seventeenth pass): off, then the share of its earlier fill that a region
  # must keep to raise the alarm.
  export LABEL="m3 scatter"
  for r in 0 0.25 0.35 0.45; do run m3 "scatter_fill_ratio_min=$r"; done
  # The shift test (seventeenth pass): off, then the share of a region's change that a shift of
  # the background may explain.
  export LABEL="m3 shift"
  for r in 0 0.5 0.6 0.7 0.8; do run m3 "shift_share_max=$r"; done
  # The silhouette gap (twentieth pass): how far above land a region the context calls sky may
  # end. The grid stops at 24 px, the gap placement links a plume's pieces across; wider gaps
  # are scored for comparison.
  export LABEL="m3 silhouette"
  for g in 3 4 5 6 8 12 16 24; do run m3 "silhouette_gap_px=$g"; done
  for g in 32 64 1000; do COMPARE=1 run m3 "silhouette_gap_px=$g"; done
  unset LABEL
fi

column -s, -t "$table"
echo "best per method (global MCC; settings within 0.005 of the best count as tied, and of those"
echo "the one with the highest cd wins: seed to seed, MCC moves ten times more than that):"
python3 - "$table" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for method in dict.fromkeys(r["method"] for r in rows):
    mine = [r for r in rows if r["method"] == method]
    best = max(float(r["mcc"]) for r in mine)
    tied = [r for r in mine if float(r["mcc"]) >= best - 0.005]
    pick = max(tied, key=lambda r: (float(r["cd"]), float(r["mcc"])))
    print(f'  {method}: {pick["setting"]} (cd {pick["cd"]}, fa {pick["fa"]}, mcc {pick["mcc"]})')
PY
