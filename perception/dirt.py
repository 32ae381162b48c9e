"""Dirt on the table, found in the wrist camera's RGB-D frame (no detector class, no scene file).

The table top is a known plane (z = 0 of the base frame) of one colour. A pixel whose depth puts
it on that plane (within ``PLANE_TOL``) but whose colour is far from the table's (CIE Lab distance
over ``COLOUR_DELTA`` from the median colour of the frame's table pixels) is dirt: a flat mark
of any colour or shape. Pixels next to anything standing on the table (an object's foot, its
shading at the base) and the robot's own pixels never count. :func:`dirt_mask` gives both the dirt
and the clean table the frame showed, so a map of the spill can also forget what a wipe has
cleared (``EnvironmentAnalyzer.remember_dirt``).
"""
from __future__ import annotations

import numpy as np

PLANE_TOL = 0.003          # m: a pixel this close to z = 0 lies on the table top (the sensor's noise is ~2 mm)
STANDING = 0.006           # m: higher than this, a pixel is of something standing on the table
COLOUR_DELTA = 30.0        # Lab distance (OpenCV's 8-bit scale) from the table's colour that is a mark
FOOT_PX = 8                # px (about 1.5 cm at half a metre) around what stands on the table that are not judged
MIN_BLOB_PX = 20           # px: a smaller blob is a speck or an edge, not a mark
MIN_TABLE_PX = 200         # fewer table pixels than this in a view: its colour is not known, nothing is judged


def dirt_mask(rgb: np.ndarray, points: np.ndarray, robot: np.ndarray | None = None
              ) -> tuple[np.ndarray, np.ndarray]:
    """(dirt, table) boolean masks of a frame: marks on the table plane, and every pixel of it judged."""
    import cv2

    z = np.nan_to_num(points[..., 2], nan=np.inf)
    plane = np.abs(z) <= PLANE_TOL
    # what stands on the table: clearly above it (the sensor's noise lifts single pixels of the
    # bare table past PLANE_TOL, so a speck is opened away first), and the robot
    above = cv2.morphologyEx((np.isfinite(z) & (z > STANDING)).astype(np.uint8), cv2.MORPH_OPEN,
                             np.ones((3, 3), np.uint8)) > 0
    if robot is not None:
        above |= robot
    k = 2 * FOOT_PX + 1
    near = cv2.dilate(above.astype(np.uint8), np.ones((k, k), np.uint8)) > 0
    judged = plane & ~near
    if judged.sum() < MIN_TABLE_PX:
        return np.zeros_like(judged), np.zeros_like(judged)
    lab = cv2.cvtColor(np.ascontiguousarray(rgb, np.uint8), cv2.COLOR_RGB2LAB).astype(np.float32)
    ref = np.median(lab[judged], axis=0)
    far = np.linalg.norm(lab - ref, axis=-1) > COLOUR_DELTA
    # a lone pixel is the sensor's speckle or an edge's, not a mark: open with a 3 x 3 square, and
    # keep only blobs the size of a mark seen from half a metre (a 9 mm mark is ~60 px there)
    dirt = cv2.morphologyEx((judged & far).astype(np.uint8), cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
    n, labels, stats, _ = cv2.connectedComponentsWithStats(dirt, connectivity=8)
    big = np.flatnonzero(stats[:, cv2.CC_STAT_AREA] >= MIN_BLOB_PX)
    dirt = np.isin(labels, big[big > 0])
    return dirt, judged
