#!/usr/bin/env python3
"""Recomputes the true views of the vtest marks files from their pelvis
marks (or, where a frame has none, its foot tips on the ground) and the
PETS 2009 camera calibration (assets/marks/README.md).

    python3 assets/marks/vtest_views.py assets/marks/vtest_crossing.marks.json
    python3 assets/marks/vtest_views.py assets/marks/vtest_grass.marks.json

For each marked frame with a pelvis it prints the pelvis on the ground
(metres), the camera's distance, and the view (theta, phi) in degrees as
core/geometry/view_sphere.h defines it: theta 0 sees the front, 90 the
person's left side, 180 the back; phi the camera's elevation seen from the
pelvis. Python 3 standard library only.
"""
import json
import math
import sys

# PETS 2009 S2.L1 View_001, Tsai model (millimetres, world z up).
DPX, DPY = 5.1273271277e-03, 4.65e-03          # mm per pixel
FOCAL, KAPPA1 = 5.5549183034, 5.1113043639e-03   # mm, 1/mm^2
CX, CY, SX = 3.2422149053e+02, 2.8256650051e+02, 1.0937855397
T = (8.2873214225e+02, -3.1754796051e+03, 3.5469298547e+04)  # world origin in the camera frame, mm
RX, RY, RZ = 2.0405458695, -8.9337703748e-01, -4.3056124791e-01

PELVIS_HEIGHT_MM = 900.0  # the middle of the hips of an adult about 1.65 m tall
WINDOW_FRAMES = 14        # the heading: a straight-line fit to the pelvis over +-14 frames (2 s)


def rotation():
    sa, ca = math.sin(RX), math.cos(RX)
    sb, cb = math.sin(RY), math.cos(RY)
    sg, cg = math.sin(RZ), math.cos(RZ)
    return [[cb * cg, cg * sa * sb - ca * sg, sa * sg + ca * cg * sb],
            [cb * sg, sa * sb * sg + ca * cg, ca * sb * sg - cg * sa],
            [-sb, cb * sa, ca * cb]]


R = rotation()
CENTRE = [-sum(R[j][i] * T[j] for j in range(3)) for i in range(3)]  # camera centre, world mm


def ray(u, v):
    """World direction of the ray through pixel (u, v) (pixel centres at integers)."""
    xd, yd = (u - CX) * DPX / SX, (v - CY) * DPY
    r2 = xd * xd + yd * yd
    xu, yu = xd * (1 + KAPPA1 * r2), yd * (1 + KAPPA1 * r2)
    return [sum(R[j][i] * c for j, c in enumerate((xu, yu, FOCAL))) for i in range(3)]


def on_plane(u, v, z):
    d = ray(u, v)
    s = (z - CENTRE[2]) / d[2]
    return [CENTRE[i] + s * d[i] for i in range(3)]


def unit(a):
    n = math.sqrt(sum(x * x for x in a))
    return [x / n for x in a]


def slope(ts, ys):
    tm, ym = sum(ts) / len(ts), sum(ys) / len(ys)
    return sum((t - tm) * (y - ym) for t, y in zip(ts, ys)) / sum((t - tm) ** 2 for t in ts)


def body_point(f):
    """The pelvis on the plane 0.9 m up; without a pelvis mark (a long coat),
    the middle of the marked foot tips on the ground, raised by 0.9 m."""
    if f.get("pelvis"):
        return on_plane(f["pelvis"][0], f["pelvis"][1], PELVIS_HEIGHT_MM)
    feet = [on_plane(u, v, 0.0) for u, v in (p for p in f.get("foot_tips", []) if p)]
    if not feet:
        return None
    return [sum(q[0] for q in feet) / len(feet), sum(q[1] for q in feet) / len(feet), PELVIS_HEIGHT_MM]


def main(path):
    frames = json.load(open(path))["frames"]
    pelvis = {int(k): body_point(f) for k, f in frames.items() if body_point(f)}
    keys = sorted(pelvis)
    for k in keys:
        near = [j for j in keys if abs(j - k) <= WINDOW_FRAMES]
        forward = unit([slope(near, [pelvis[j][0] for j in near]), slope(near, [pelvis[j][1] for j in near]), 0.0])
        left = [-forward[1], forward[0], 0.0]  # up x forward, z up
        to_camera = unit([c - p for c, p in zip(CENTRE, pelvis[k])])
        theta = math.degrees(math.atan2(sum(a * b for a, b in zip(to_camera, left)),
                                        sum(a * b for a, b in zip(to_camera, forward)))) % 360.0
        phi = math.degrees(math.asin(to_camera[2]))
        distance = math.dist(CENTRE, pelvis[k]) / 1000.0
        print("frame %3d  ground (%6.2f, %6.2f) m  distance %4.1f m  theta %5.1f  phi %4.1f" %
              (k, pelvis[k][0] / 1000, pelvis[k][1] / 1000, distance, theta, phi))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "assets/marks/vtest_crossing.marks.json")
