#!/usr/bin/env python3
"""Writes brick.obj: a toy building brick (2x2 studs), 148 triangles, authored for posegrasp.

Body 32 x 32 x 19 mm centred on the origin; four 12-sided studs (r 4.8 mm, h 3.4 mm) on top.
Coordinates in metres, triangles counter-clockwise seen from outside.
"""
import math

hx, hy, hz = 0.016, 0.016, 0.0095
r, h, n = 0.0048, 0.0034, 12
v, f = [], []

def vert(x, y, z):
    v.append((x, y, z))
    return len(v)  # OBJ indices are 1-based

# Body: 8 corners, 6 faces as 2 triangles each.
c = [vert(sx * hx, sy * hy, sz * hz) for sz in (-1, 1) for sy in (-1, 1) for sx in (-1, 1)]
quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
for a, b, cc, d in quads:
    f.append((c[a], c[b], c[cc]))
    f.append((c[a], c[cc], c[d]))

for cx in (-0.008, 0.008):
    for cy in (-0.008, 0.008):
        bottom = [vert(cx + r * math.cos(2 * math.pi * k / n), cy + r * math.sin(2 * math.pi * k / n), hz) for k in range(n)]
        top = [vert(cx + r * math.cos(2 * math.pi * k / n), cy + r * math.sin(2 * math.pi * k / n), hz + h) for k in range(n)]
        for k in range(n):
            k2 = (k + 1) % n
            f.append((bottom[k], bottom[k2], top[k2]))
            f.append((bottom[k], top[k2], top[k]))
        for k in range(1, n - 1):
            f.append((top[0], top[k], top[k + 1]))

with open("brick.obj", "w") as out:
    out.write("# posegrasp toy brick: %d vertices, %d triangles, metres\n" % (len(v), len(f)))
    for x, y, z in v:
        out.write("v %.6f %.6f %.6f\n" % (x, y, z))
    for a, b, cc in f:
        out.write("f %d %d %d\n" % (a, b, cc))
print(len(f), "triangles")
