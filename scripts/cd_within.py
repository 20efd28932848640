#!/usr/bin/env python3
"""cd and smoke sequences detected within a source distance, per run of a `vigil eval` report.

Usage: scripts/cd_within.py REPORT/summary.json [LIMIT_M]
LIMIT_M defaults to 9210 m, the farthest detection in the paper's Table 1: the reach its cd 0.776
was measured within (docs/EVALUATION.md).
"""
import json
import sys


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    limit_m = float(sys.argv[2]) if len(sys.argv) == 3 else 9210.0
    for run in json.load(open(sys.argv[1]))["runs"]:
        frames = detected_frames = sequences = detected = 0
        for s in run["per_sequence"]:
            distance_m = s.get("source_distance_m")
            if not s["smoke"] or distance_m is None or distance_m > limit_m:
                continue
            frames += s["smoke_frames"]
            detected_frames += s["detected_frames"]
            sequences += 1
            detected += s["detected"]
        cd = detected_frames / frames if frames else 0.0
        print(f'{run["method"]} - {run["variant"]}: within {limit_m:.0f} m, cd {cd:.3f} '
              f'({detected_frames} of {frames} smoke images), {detected} of {sequences} sequences')


if __name__ == "__main__":
    main()
