#!/usr/bin/env python3
"""Writes the example meshes of assets/meshes (engine/rig/bodies.h: cart.mesh,
clutter), both of them plausible shapes, not measured ones:

- cart_belt_clamp.obj, in metres, in the cart's frame (origin at the pivot, x along
  the rail, y up, z toward the camera): the cart's 0.12 x 0.07 x 0.06 m box with the
  belt's clamp on its top behind the pivot, the belt's two strands leaving it to the
  rail's ends, and two cap screws on its front.
- power_supply.stl, binary STL in millimetres, in the world frame: a bench power
  supply with two knobs on the table behind the rail's left end, where the cart
  passes in front of it.

The same files every run."""
import math
import struct
import sys
from pathlib import Path


def box(lo, hi):
    """the 12 triangles of an axis-aligned box, outward"""
    v = [(hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1], hi[2] if i & 4 else lo[2]) for i in range(8)]
    faces = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4),
             (2, 6, 3), (3, 6, 7), (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]
    return [(v[a], v[b], v[c]) for a, b, c in faces]


def cylinder_z(centre, radius, z0, z1, sides=16):
    """a cylinder along z (facing the camera) with its front cap"""
    tris = []
    cx, cy = centre
    for k in range(sides):
        a0, a1 = 2 * math.pi * k / sides, 2 * math.pi * (k + 1) / sides
        p0 = (cx + radius * math.cos(a0), cy + radius * math.sin(a0))
        p1 = (cx + radius * math.cos(a1), cy + radius * math.sin(a1))
        tris.append(((*p0, z0), (*p1, z0), (*p1, z1)))
        tris.append(((*p0, z0), (*p1, z1), (*p0, z1)))
        tris.append(((cx, cy, z1), (*p0, z1), (*p1, z1)))
    return tris


def write_obj(path, tris):
    with open(path, "w") as f:
        f.write("# " + path.name + ": made by scripts/make_meshes.py, metres\n")
        for t in tris:
            for p in t:
                f.write("v %.6f %.6f %.6f\n" % p)
        for i in range(len(tris)):
            f.write("f %d %d %d\n" % (3 * i + 1, 3 * i + 2, 3 * i + 3))


def write_binary_stl(path, tris, scale):
    with open(path, "wb") as f:
        f.write(b"made by scripts/make_meshes.py, millimetres".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", 0.0, 0.0, 0.0))
            for p in t:
                f.write(struct.pack("<3f", *(scale * c for c in p)))
            f.write(struct.pack("<H", 0))


def main(out):
    out.mkdir(parents=True, exist_ok=True)
    # the cart: top at y = 0.01, bottom at -0.06, front face z = 0, back z = -0.06
    cart = box((-0.06, -0.06, -0.06), (0.06, 0.01, 0.0))
    cart += box((-0.035, 0.01, -0.055), (0.035, 0.03, -0.03))  # the belt clamp, behind the pivot
    for x in (-0.045, 0.045):  # cap screws on the front face
        cart += cylinder_z((x, -0.045), 0.004, 0.0, 0.003)
    write_obj(out / "cart_belt_clamp.obj", cart)
    # the power supply: on the table (top y = -0.12) at x in [-0.58, -0.42], front z = -0.105
    psu = box((-0.58, -0.12, -0.19), (-0.42, 0.0, -0.105))
    for x in (-0.55, -0.52):
        psu += cylinder_z((x, -0.02), 0.008, -0.105, -0.09)
    write_binary_stl(out / "power_supply.stl", psu, 1000.0)


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent / "assets" / "meshes")
