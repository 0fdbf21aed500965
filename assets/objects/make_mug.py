"""Writes mug.obj: a mug authored for posegrasp (metres, origin at the centre of its base, z up).

A cylindrical cup (outer radius 36 mm, wall 3 mm, height 95 mm, base 5 mm thick) with a rounded
rim and a handle (a tube along a half circle on the +x side, its two ends sunk into the wall): two
closed surfaces, each consistently wound counter-clockwise seen from outside (outward normals);
4,512 triangles. Run: python3 make_mug.py > mug.obj
"""
import math

N = 64            # segments around
R_OUT, WALL, H, BASE = 0.036, 0.003, 0.095, 0.005
R_IN = R_OUT - WALL

verts, faces = [], []


def v(x, y, z):
    verts.append((x, y, z))
    return len(verts)


def ring(r, z):
    return [v(r * math.cos(2 * math.pi * i / N), r * math.sin(2 * math.pi * i / N), z) for i in range(N)]


def band(a, b, outward=True):
    """Quads between rings a (lower) and b (upper); outward normals when outward."""
    for i in range(N):
        j = (i + 1) % N
        if outward:
            faces.append((a[i], a[j], b[j]))
            faces.append((a[i], b[j], b[i]))
        else:
            faces.append((a[i], b[j], a[j]))
            faces.append((a[i], b[i], b[j]))


def cap(r, centre, up):
    c = v(0.0, 0.0, centre)
    for i in range(N):
        j = (i + 1) % N
        faces.append((c, r[i], r[j]) if up else (c, r[j], r[i]))


# Outer wall in 12 bands, rim as a half circle of 6 steps, inner wall down to the base's top.
outer = [ring(R_OUT, H * k / 12) for k in range(12)] + [ring(R_OUT, H - WALL / 2)]
for a, b in zip(outer, outer[1:]):
    band(a, b, True)
rim = [outer[-1]]
for k in range(1, 6):
    t = math.pi * k / 6
    rim.append(ring(R_IN + WALL / 2 + WALL / 2 * math.cos(t), H - WALL / 2 + WALL / 2 * math.sin(t)))
rim.append(ring(R_IN, H - WALL / 2))
for a, b in zip(rim, rim[1:]):
    band(a, b, True)
inner = [rim[-1]] + [ring(R_IN, H - WALL / 2 - (H - WALL / 2 - BASE) * k / 10) for k in range(1, 11)]
for a, b in zip(inner, inner[1:]):
    band(b, a, False)
cap(inner[-1], BASE, True)     # the cup's floor, facing up
cap(outer[0], 0.0, False)      # the base underneath, facing down

# Handle: a tube (radius 5 mm, 16 sides) along a half circle of radius 28 mm in the x–z plane,
# centred at mid height 1.5 mm inside the outer wall, so that its two end caps (34.5–34.9 mm from
# the axis) lie within the 3 mm wall.
TUBE, SIDES, STEPS, BEND = 0.005, 16, 24, 0.028
cx, cz = R_OUT - 0.0015, H / 2
rings = []
for s in range(STEPS + 1):
    a = -math.pi / 2 + math.pi * s / STEPS
    px, pz = cx + BEND * math.cos(a), cz + BEND * math.sin(a)
    nx, nz = math.cos(a), math.sin(a)   # radial direction of the bend, in x–z
    r = []
    for k in range(SIDES):
        b = 2 * math.pi * k / SIDES
        r.append(v(px + TUBE * math.cos(b) * nx, TUBE * math.sin(b), pz + TUBE * math.cos(b) * nz))
    rings.append(r)
for a, b in zip(rings, rings[1:]):
    for k in range(SIDES):
        m = (k + 1) % SIDES
        faces.append((a[k], b[m], b[k]))
        faces.append((a[k], a[m], b[m]))
# The tube's two end caps (buried in the wall), wound with the tube: outward normals.
for end, flip in ((rings[0], True), (rings[-1], False)):
    c = v(sum(verts[i - 1][0] for i in end) / SIDES, 0.0, sum(verts[i - 1][2] for i in end) / SIDES)
    for k in range(SIDES):
        m = (k + 1) % SIDES
        faces.append((c, end[m], end[k]) if flip else (c, end[k], end[m]))

print("# mug authored for posegrasp by assets/objects/make_mug.py (metres, z up)")
for x, y, z in verts:
    print(f"v {x:.6f} {y:.6f} {z:.6f}")
for a, b, c in faces:
    print(f"f {a} {b} {c}")
