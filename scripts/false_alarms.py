#!/usr/bin/env python3
"""Where a run's false alarms are: each sequence's frames alarmed without smoke, and the tracks
that held those alarms (docs/EVALUATION.md, thirty-third pass).

Reads the per-sequence files of `vigil eval ... --trace-regions --out R` (frames.csv and
regions.csv under R/<method>-<variant>/, one directory per sequence, or per seed and sequence
when several suites are pooled; without --trace-regions only the frame counts). For every track with an alarm off the smoke it prints its
alarmed frames, the range of its box and pixel count, its median distance and the longest time
its outline (box and pixel count) held still while alarmed, the quantity the growth rule's
still release reads (AdaptationParams::still_outline_cells).

Usage: scripts/false_alarms.py R/m3-adaptive [R/m3-standard ...]
"""
import collections
import csv
import pathlib
import statistics
import sys


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def longest_still_alarm_s(rows):
    """Longest span, s, over which an alarmed region kept its box and pixel count."""
    best, start_s, last_key = 0.0, None, None
    for r in rows:
        key = (r["x"], r["y"], r["width"], r["height"], r["pixels"])
        if key != last_key:
            start_s, last_key = float(r["t_s"]), key
        if r["alarm"] == "1":
            best = max(best, float(r["t_s"]) - start_s)
    return best


def report_sequence(sequence_dir, name):
    frames = read_rows(sequence_dir / "frames.csv")
    false_frames = [f["frame"] for f in frames if f["gt_smoke"] == "0" and f["alarm"] == "1"]
    if not false_frames:
        return 0
    print(f"{name}: {len(false_frames)} false-alarm frames, from frame {false_frames[0]}")
    if not (sequence_dir / "regions.csv").is_file():
        print("  (no regions.csv: run vigil eval with --trace-regions for the tracks)")
        return len(false_frames)
    tracks = collections.defaultdict(list)
    for r in read_rows(sequence_dir / "regions.csv"):
        tracks[r["track"]].append(r)
    for track, rows in sorted(tracks.items(), key=lambda kv: int(kv[0])):
        off_smoke = [r for r in rows if r["alarm"] == "1" and float(r["on_smoke_px"]) == 0]
        if not off_smoke:
            continue
        widths = [int(r["width"]) for r in off_smoke]
        heights = [int(r["height"]) for r in off_smoke]
        pixels = [int(r["pixels"]) for r in off_smoke]
        distance_m = statistics.median(float(r["distance_median_m"]) for r in off_smoke)
        print(
            f"  track {track}: {len(off_smoke)} frames from {off_smoke[0]['frame']}, "
            f"box {min(widths)}-{max(widths)} x {min(heights)}-{max(heights)} px, "
            f"{min(pixels)}-{max(pixels)} px, median distance {distance_m:.0f} m, "
            f"outline still for up to {longest_still_alarm_s(rows):.0f} s while alarmed"
        )
    return len(false_frames)


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    for root in map(pathlib.Path, argv[1:]):
        if not root.is_dir():
            sys.exit(f"{root}: not a directory (a --trace-regions run's <method>-<variant>)")
        sequences = sorted(p.parent for p in root.rglob("frames.csv"))
        if not sequences:
            sys.exit(f"{root}: no frames.csv below it (a vigil eval report's <method>-<variant>?)")
        total = sum(report_sequence(s, str(s.relative_to(root))) for s in sequences)
        print(f"{root}: {total} false-alarm frames in {len(sequences)} sequences")


if __name__ == "__main__":
    main(sys.argv)
