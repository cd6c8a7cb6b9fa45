#!/usr/bin/env python3
"""A depth-only grasp detector for `graspbench trials --detector exec` (docs/bring-your-own.md).

Protocol: one JSON request per line on stdin, {"id", "rgb", "depth", "camera"} (paths of rgb.png,
depth.tiff and camera.json); one JSON reply per line on stdout, {"id", "grasps": [...]}, flushed at once.
Anything else this program prints goes to stderr.

Method: the table is the most common depth in the image (the camera looks down at it); pixels more than
MIN_HEIGHT_M nearer than it are objects. Each object region is fitted with the smallest rotated rectangle
(cv2.minAreaRect); the jaws close across its minor axis, on the chord of the region nearest the rectangle's
centre that fits the gripper's stroke, a few of them, then across the major axis (for an L or a T); when
nothing fits, the same on the region's upper half (perspective shows the sides of a tall object). Regions
are ranked by height: the highest first. Needs numpy and OpenCV (Debian: python3-numpy, python3-opencv).
"""

import json
import sys

import cv2
import numpy as np

MIN_HEIGHT_M = 0.01      # above the table: object
MIN_REGION_PX = 50       # smaller regions are noise
DEPTH_BIN_M = 0.002      # histogram bin for finding the table
MAX_OPENING_M = 0.08     # the gripper's stroke
MARGIN_M = 0.01          # added to the object's width so that the open jaws clear it
PAD_M = 0.02             # finger pad size: the rectangle's height
CHORD_STEP_PX = 4        # spacing of the chords tried along an object
CHORDS_PER_AXIS = 3      # candidates per object and closing direction


def table_depth(depth):
    """The most common valid depth, metres: the support surface under a downward-looking camera."""
    valid = depth[depth > 0]
    if valid.size == 0:
        return None
    bins = np.round(valid / DEPTH_BIN_M).astype(np.int64)
    return float(np.bincount(bins).argmax()) * DEPTH_BIN_M


def detect(depth, fx, fy):
    table = table_depth(depth)
    if table is None:
        return []
    mask = ((depth > 0) & (depth < table - MIN_HEIGHT_M)).astype(np.uint8)
    mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
    count, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    regions = []
    for label in range(1, count):
        if stats[label, cv2.CC_STAT_AREA] < MIN_REGION_PX:
            continue
        region = labels == label
        height = table - float(np.percentile(depth[region], 5))  # robust top of the region
        regions.append((height, region))
    regions.sort(key=lambda r: -r[0])

    grasps = []
    for rank, (height, region) in enumerate(regions):
        candidates = chords(region, table - height / 2, fx, fy)
        if not candidates:
            # Too wide all round: perspective shows the sides of a tall object. Try its upper half alone.
            top = region & (depth < table - height / 2)
            candidates = chords(top, table - height * 0.75, fx, fy)
        for k, (off_centre, centre, width_px, height_px, closing_deg) in enumerate(candidates):
            # Rounded: a hundredth of a pixel is finer than any depth image resolves.
            grasps.append({
                "x": round(float(centre[0]), 2), "y": round(float(centre[1]), 2),
                "width": round(width_px, 2), "height": round(height_px, 2),
                "angle": round(float(np.deg2rad(closing_deg)), 4),
                # Highest region first; within it, across the minor axis first, off-centre chords lower.
                "confidence": round(0.9 / (1 + rank) / (1 + k) * (1 - 0.5 * off_centre), 3),
                "branch": "depth_peak",
            })
    grasps.sort(key=lambda g: -g["confidence"])
    return grasps


def chords(region, z, fx, fy):
    """Grasps across `region` whose jaws meet at depth z: chords along its minimum-area rectangle's minor axis,
    then along its major axis, up to CHORDS_PER_AXIS each, nearest the centre first. Each is (offset from the
    centre as a fraction of the rectangle's length, midpoint, opening px, pad px, closing direction in degrees)."""
    points = cv2.findNonZero(region.astype(np.uint8))
    if points is None or len(points) < MIN_REGION_PX:
        return []
    (cx, cy), (w, h), angle_deg = cv2.minAreaRect(points)
    px_per_m = 0.5 * (fx + fy) / z
    # cv2's angle is the direction of the side of length w.
    minor_deg, major_deg = (angle_deg, angle_deg + 90.0) if w <= h else (angle_deg + 90.0, angle_deg)
    out = []
    for closing_deg, along_deg, along_px in ((minor_deg, major_deg, max(w, h)), (major_deg, minor_deg, min(w, h))):
        closing = np.array([np.cos(np.deg2rad(closing_deg)), np.sin(np.deg2rad(closing_deg))])
        along = np.array([np.cos(np.deg2rad(along_deg)), np.sin(np.deg2rad(along_deg))])
        found = 0
        for offset in sorted(np.arange(-along_px / 2, along_px / 2 + 1e-9, CHORD_STEP_PX), key=abs):
            chord = chord_across(region, np.array([cx, cy]) + offset * along, closing)
            if chord is None:
                continue
            centre, length_px = chord
            opening_m = (length_px + 1) / px_per_m + MARGIN_M
            if opening_m <= MAX_OPENING_M:
                out.append((abs(offset) / max(along_px, 1.0), centre, opening_m * px_per_m, PAD_M * px_per_m, closing_deg))
                found += 1
                if found == CHORDS_PER_AXIS:
                    break
    return out


def chord_across(region, point, direction):
    """The chord of `region` through `point` along `direction`: (midpoint, length in pixels), or None when
    the point lies outside the region or the chord reaches the image border."""
    rows, cols = region.shape

    def inside(p):
        c, r = int(round(p[0])), int(round(p[1]))
        return 0 <= r < rows and 0 <= c < cols and region[r, c]

    if not inside(point):
        return None
    ends = []
    for sign in (1.0, -1.0):
        steps = 0
        while inside(point + sign * (steps + 1) * direction):
            steps += 1
        edge = point + sign * (steps + 1) * direction
        if not (0 <= edge[0] < cols and 0 <= edge[1] < rows):
            return None
        ends.append(point + sign * steps * direction)
    return (ends[0] + ends[1]) / 2, float(np.linalg.norm(ends[0] - ends[1]))


def main():
    for line in sys.stdin:
        request = json.loads(line)
        with open(request["camera"]) as f:
            camera = json.load(f)
        depth = cv2.imread(request["depth"], cv2.IMREAD_UNCHANGED)
        if depth is None or depth.dtype != np.float32:
            raise SystemExit(f"{request['depth']}: expected a 32-bit float TIFF")
        reply = {"id": request["id"], "grasps": detect(depth, camera["fx"], camera["fy"])}
        sys.stdout.write(json.dumps(reply) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
