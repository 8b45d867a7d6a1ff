#!/usr/bin/env python3
"""bench/rotations.py - Euler against quaternion rotations on real clips.

For each clip, kernel and speed, runs `reparam --rotations euler` and
`--rotations quat` with `--map`, and measures each joint's output rotation
against the slerp of the two input rotations around its position (the
geodesic between the poses a frame apart: what an animator's eye takes as
the motion between them). Prints, per mode, the worst angle, the 99.9th
percentile and the mean, in degrees, over every joint and frame.

    python3 bench/rotations.py build/reparam CLIP.bvh...
"""
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "cli"))
from bvh_check import read, joints, quat_of, dot  # noqa: E402


def slerp(q0, q1, f):
    c = max(-1.0, min(1.0, dot(q0, q1)))
    th = math.acos(c)
    if th < 1e-9:
        return q0
    s = math.sin(th)
    return [(math.sin((1 - f) * th) * x + math.sin(f * th) * y) / s for x, y in zip(q0, q1)]


def angle(a, b):
    return math.degrees(2 * math.acos(max(-1.0, min(1.0, abs(dot(a, b))))))


def measure(inp, out, mapfile):
    names, a = read(inp)
    _, b = read(out)
    pos = [float(l.split(",")[1]) for l in open(mapfile).read().split("\n")[1:] if l]
    errs = []
    for idx, axes in joints(names):
        qs = [quat_of([float(r[c]) for c in idx], axes) for r in a]
        for k, p in enumerate(pos):
            i = min(int(math.floor(p)), len(qs) - 1)
            q0, q1 = qs[i], qs[min(i + 1, len(qs) - 1)]
            if dot(q0, q1) < 0:
                q1 = [-x for x in q1]
            errs.append(angle(quat_of([float(b[k][c]) for c in idx], axes),
                              slerp(q0, q1, p - i)))
    errs.sort()
    return errs[-1], errs[int(0.999 * (len(errs) - 1))], sum(errs) / len(errs)


def main():
    cli, clips = sys.argv[1], sys.argv[2:]
    print("%-22s %-7s %-6s  %-26s  %-26s" % ("clip", "kernel", "v", "euler: max p99.9 mean (deg)",
                                             "quat: max p99.9 mean (deg)"))
    with tempfile.TemporaryDirectory() as t:
        for clip in clips:
            for kernel in ("linear", "cubic"):
                for v in ("0.5", "0.37"):
                    row = []
                    for mode in ("euler", "quat"):
                        out, m = os.path.join(t, "o.bvh"), os.path.join(t, "m.csv")
                        subprocess.run([cli, "-q", kernel, "-v", v, "--rotations", mode,
                                        "--map", m, clip, out], check=True)
                        row.append("%8.3f %7.3f %8.4f" % measure(clip, out, m))
                    print("%-22s %-7s %-6s  %-26s  %-26s" % (os.path.basename(clip)[:22], kernel,
                                                              v, row[0], row[1]))


if __name__ == "__main__":
    main()
