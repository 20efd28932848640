#!/usr/bin/env python3
"""How much a sequence's plume changes its pixels, against the noise around it.

Usage: scripts/plume_contrast.py SEQUENCE_DIR [STEP_FRAMES]

For every STEP_FRAMES-th frame (default 20) from the first smoke frame on: the grey change of the
ground-truth mask's pixels from the frame before the first smoke pixel (mean), and the change in a
box 20 px around the mask (mean and spread: the frame-to-frame noise plus any light change). A
plume whose mean change is within the box's spread is at a signal-to-noise ratio of about 1 per
pixel (docs/EVALUATION.md, thirty-second pass). Needs python3-opencv and python3-numpy (apt),
which the build does not.
"""
import json
import sys

import cv2
import numpy as np

RING_PX = 20  # how far around the mask's box the surroundings are read


def grey(path):
    image = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    if image is None:
        sys.exit(path + ": not a readable image")
    return image.astype(np.float32)


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    root = sys.argv[1].rstrip("/") + "/"
    step = int(sys.argv[2]) if len(sys.argv) == 3 else 20
    frames = json.load(open(root + "manifest.json"))["frames"]
    smoky = [i for i, f in enumerate(frames) if f["smoke"]]
    if not smoky:
        sys.exit(root + ": no smoke frame")
    first = smoky[0]
    before = grey(root + frames[max(first - 1, 0)]["image"])
    print("frame mask_px change_grey surround_change_grey surround_spread_grey")
    for i in range(first, len(frames), step):
        mask = grey(root + frames[i]["mask"])
        ys, xs = np.nonzero(mask)
        if len(xs) == 0:
            continue
        change = grey(root + frames[i]["image"]) - before
        box = change[max(ys.min() - RING_PX, 0):ys.max() + RING_PX,
                     max(xs.min() - RING_PX, 0):xs.max() + RING_PX]
        print("%d %d %.2f %.2f %.2f" % (i, len(xs), change[mask > 0].mean(), box.mean(), box.std()))


if __name__ == "__main__":
    main()
