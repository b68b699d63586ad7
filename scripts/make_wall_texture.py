#!/usr/bin/env python3
"""Writes assets/textures/lab_wall.png: a lab wall behind the bench, 2.0 m x 1.5 m at
2.5 mm a pixel, grey level = diffuse reflectance x 255 (engine/rig/bodies.h).
Painted wall (0.78 with a little unevenness), a poster, a cable duct and a cable, a
socket, a skirting board. Seeded: the same file every run."""
import sys

import numpy as np
from matplotlib import image

W_M, H_M, PX_M = 2.0, 1.5, 0.0025
w, h = int(W_M / PX_M), int(H_M / PX_M)
rng = np.random.default_rng(7)
x = (np.arange(w) + 0.5) * PX_M  # from the tile's left edge, m
y = H_M - (np.arange(h) + 0.5) * PX_M  # above the wall's bottom, m (row 0 at the top)
X, Y = np.meshgrid(x, y)

# paint: 0.78 with slow unevenness of about ±0.02
wall = np.full((h, w), 0.78)
for _ in range(12):
    cx, cy, r = rng.uniform(0, W_M), rng.uniform(0, H_M), rng.uniform(0.1, 0.4)
    wall += rng.uniform(-0.02, 0.02) * np.exp(-((X - cx) ** 2 + (Y - cy) ** 2) / (2 * r * r))


def box(x0, y0, x1, y1, value):
    wall[(X >= x0) & (X < x1) & (Y >= y0) & (Y < y1)] = value


# a poster right of the bench: a dark frame, a picture, lines of text
box(0.15, 0.55, 0.65, 1.25, 0.12)
box(0.17, 0.57, 0.63, 1.23, 0.88)
box(0.20, 0.90, 0.60, 1.20, 0.35)
for i, row in enumerate(np.arange(0.62, 0.88, 0.03)):
    length = rng.uniform(0.2, 0.4)
    box(0.20, row, 0.20 + length, row + 0.012, 0.25 + 0.1 * (i % 2))
# a cable duct along the wall, a cable hanging from it, a socket
box(0.0, 1.32, W_M, 1.38, 0.62)
box(1.62, 0.05, 1.628, 1.32, 0.10)
box(1.55, 0.25, 1.69, 0.33, 0.70)
box(1.58, 0.27, 1.60, 0.30, 0.15)
box(1.64, 0.27, 1.66, 0.30, 0.15)
# a skirting board at the bottom
box(0.0, 0.0, W_M, 0.06, 0.55)

out = sys.argv[1] if len(sys.argv) > 1 else "assets/textures/lab_wall.png"
grey = np.clip(np.round(wall * 255), 0, 255).astype(np.uint8)
image.imsave(out, grey, cmap="gray", vmin=0, vmax=255, pil_kwargs={"optimize": True})
