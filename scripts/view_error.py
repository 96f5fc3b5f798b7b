#!/usr/bin/env python3
"""View error of a track against a render's truth (docs/design.md 4.5).

usage: view_error.py TRACK.json TRUTH.json
Prints the great-circle error between the tracked and the true view at the
last frame, and its mean over the second half of the clip (the true view of a
static camera changes as the person walks).
"""
import json
import math
import sys


def direction(theta_deg, phi_deg):
    t, p = math.radians(theta_deg), math.radians(phi_deg)
    return (math.sin(t) * math.cos(p), math.sin(p), math.cos(t) * math.cos(p))


def angle_deg(a, b):
    da, db = direction(*a), direction(*b)
    dot = max(-1.0, min(1.0, sum(x * y for x, y in zip(da, db))))
    return math.degrees(math.acos(dot))


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    track = json.load(open(sys.argv[1]))
    truth = json.load(open(sys.argv[2]))
    true_view = {f["frame"]: (f["view"]["theta_deg"], f["view"]["phi_deg"]) for f in truth["frames"]}
    errors = []
    for f in track["frames"]:
        if not f["started"] or f["frame"] not in true_view:
            continue
        errors.append((f["frame"], angle_deg((f["view"]["theta_deg"], f["view"]["phi_deg"]), true_view[f["frame"]]),
                       f["view"]["theta_deg"], true_view[f["frame"]][0]))
    if not errors:
        sys.exit("no started frame with a true view")
    half = errors[len(errors) // 2:]
    last = errors[-1]
    print("final %.1f deg (theta %.1f, true %.1f); second-half mean %.1f deg; all-frames mean %.1f deg" %
          (last[1], last[2], last[3], sum(e[1] for e in half) / len(half), sum(e[1] for e in errors) / len(errors)))


if __name__ == "__main__":
    main()
