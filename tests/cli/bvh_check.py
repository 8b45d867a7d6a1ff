#!/usr/bin/env python3
"""bvh_check.py - checks of retimed BVH files, computed independently of
reparam (tests/cli/bvh.sh runs them):

  interp IN OUT MAP   with the linear kernel and h <= 1: each output value is
                      the tent interpolation, at the map's own position, of
                      the input's unwrapped angles (positions as they are),
                      and lies in the input's range of that channel
  still IN OUT        every channel constant in IN has the same text in OUT
  spin IN OUT         every rotation channel of OUT, unwrapped, turns the way
                      IN does, never by more than 180 degrees a frame
  spinclip FILE       write a clip whose rotations turn 3.5 times (7 wraps)
  quat IN OUT MAP [TOL [SLERP_TOL]]
                      --rotations quat with the linear kernel and h <= 1: each
                      joint's output rotation is the normalized linear blend
                      of its two neighbouring input quaternions (each on the
                      hemisphere of the one before) within TOL (1e-9: give
                      the clip enough decimals), and within SLERP_TOL (1e-3
                      rad) of their slerp
  quatclip FILE       write a clip of two joints turning fast in two orders,
                      with 12 decimals

Exit 0 when the check holds, 1 with a message when not.
"""
import math
import sys


def read(path):
    data = open(path, "rb").read().decode("latin-1")
    lines = data.replace("\r\n", "\n").replace("\r", "\n").split("\n")
    names, joint, stack = [], None, []
    i = 0
    while not lines[i].strip().upper().startswith("MOTION"):
        w = lines[i].split()
        if w and w[0].upper() in ("ROOT", "JOINT"):
            joint = " ".join(w[1:]).rstrip("{").strip()
        if w and w[0].upper() == "CHANNELS":
            names += [(joint, c) for c in w[2:]]
        i += 1
    frames = int(lines[i + 1].split()[1])
    toks = " ".join(lines[i + 3:]).split()
    C = len(names)
    rows = [toks[k * C:(k + 1) * C] for k in range(frames)]
    if len(toks) != frames * C:
        sys.exit("%s: %d values for %d frames of %d channels" % (path, len(toks), frames, C))
    return names, rows


def is_rot(name):
    return name[1].lower().endswith("rotation")


def unwrap(xs):
    out, off, prev = [], 0.0, None
    for x in xs:
        u = x + off
        if prev is not None and abs(u - prev) > 180:
            off -= 360 * math.floor((u - prev) / 360 + 0.5)
            u = x + off
        out.append(u)
        prev = u
    return out


def decimals(tok):
    m = tok.lower().split("e")[0]
    return len(m.split(".")[1]) if "." in m else 0


def interp(inp, out, mapfile):
    names, a = read(inp)
    _, b = read(out)
    pos = [float(l.split(",")[1]) for l in open(mapfile).read().split("\n")[1:] if l]
    if len(pos) != len(b):
        sys.exit("map has %d rows, output %d frames" % (len(pos), len(b)))
    worst = 0.0
    for c, nm in enumerate(names):
        col = [float(r[c]) for r in a]
        u = unwrap(col) if is_rot(nm) else col
        lo, hi = min(col), max(col)
        unit = 10.0 ** -max(decimals(r[c]) for r in a)
        for k, p in enumerate(pos):
            i = min(int(math.floor(p)), len(u) - 1)
            f = p - i
            want = u[i] if f == 0 else (1 - f) * u[i] + f * u[min(i + 1, len(u) - 1)]
            got = float(b[k][c])
            d = got - want
            if is_rot(nm):
                d = (d + 180) % 360 - 180
                win = lo - (360 - (hi - lo)) / 2 if hi - lo < 360 else lo
                if not (lo <= got <= hi or win - unit <= got <= win + 360 + unit):
                    sys.exit("%s.%s frame %d: %s is outside the input's range [%g, %g]"
                             % (nm[0], nm[1], k, b[k][c], lo, hi))
            if abs(d) > unit / 2 + 1e-9 * max(1.0, abs(want)):
                sys.exit("%s.%s frame %d (position %.6f): %s, expected %.6f"
                         % (nm[0], nm[1], k, p, b[k][c], want))
            worst = max(worst, abs(d) / unit)
    print("interp: %d frames x %d channels within %.3f of a unit" % (len(b), len(names), worst))


def still(inp, out):
    names, a = read(inp)
    _, b = read(out)
    n = 0
    for c, nm in enumerate(names):
        if len(set(r[c] for r in a)) == 1:
            n += 1
            bad = [k for k, r in enumerate(b) if r[c] != a[0][c]]
            if bad:
                sys.exit("%s.%s is constant %s in the input, %s in output frame %d"
                         % (nm[0], nm[1], a[0][c], b[bad[0]][c], bad[0]))
    if n == 0:
        sys.exit("no constant channel in %s" % inp)
    print("still: %d constant channels kept" % n)


def spin(inp, out):
    names, a = read(inp)
    _, b = read(out)
    for c, nm in enumerate(names):
        if not is_rot(nm):
            continue
        ui = unwrap([float(r[c]) for r in a])
        uo = unwrap([float(r[c]) for r in b])
        si = max(abs(ui[k] - ui[k - 1]) for k in range(1, len(ui)))
        so = max(abs(uo[k] - uo[k - 1]) for k in range(1, len(uo)))
        # the velocity is at most 2: a frame of output is at most ~2 of input
        if so > 2.2 * si + 1e-6 or so >= 180:
            sys.exit("%s.%s: an output step of %.4f degrees (input steps at most %.4f)"
                     % (nm[0], nm[1], so, si))
        turn_in, turn_out = ui[-1] - ui[0], uo[-1] - uo[0]
        if abs(turn_in - turn_out) > 1e-3 + 2 * si:
            sys.exit("%s.%s: the input turns %.3f degrees, the output %.3f"
                     % (nm[0], nm[1], turn_in, turn_out))
    print("spin: no spin through the seam")


def spinclip(path):
    h = ["HIERARCHY", "ROOT Hips", "{", "\tOFFSET 0.00 0.00 0.00",
         "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",
         "\tEnd Site", "\t{", "\t\tOFFSET 0.00 1.00 0.00", "\t}", "}", "MOTION",
         "Frames: 360", "Frame Time: 0.033333"]
    rows = []
    for k in range(360):
        z = 3.5 * 360 * k / 359.0
        x = -2.5 * 360 * k / 359.0 + 90
        rows.append("%.4f %.4f %.4f %.4f %.4f %.4f" % (
            0.01 * k, 10.0, 0.0, (z + 180) % 360 - 180, (x + 180) % 360 - 180,
            30 * math.sin(k / 20.0)))
    open(path, "w", newline="").write("\r\n".join(h) + "\r\n" + "\n".join(rows) + "\n")


def joints(names):
    """Each joint's rotation channels, in file order: [(indices, axes)]."""
    out, seen = [], {}
    for c, (j, ch) in enumerate(names):
        if ch.lower().endswith("rotation"):
            seen.setdefault(j, []).append(c)
    for j, idx in seen.items():
        if len(idx) == 3:
            out.append((idx, "".join(names[c][1][0].upper() for c in idx)))
    return out


def matrix(axis, deg):
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    if axis == "X":
        return [[1, 0, 0], [0, c, -s], [0, s, c]]
    if axis == "Y":
        return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def quat_of(angles, axes):
    """The rotation R = R1 R2 R3 as a unit quaternion, through its matrix
    (not the way reparam computes it)."""
    m = mat_mul(mat_mul(matrix(axes[0], angles[0]), matrix(axes[1], angles[1])),
                matrix(axes[2], angles[2]))
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0:
        s = math.sqrt(tr + 1) * 2
        q = [s / 4, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s]
    elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
        s = math.sqrt(1 + m[0][0] - m[1][1] - m[2][2]) * 2
        q = [(m[2][1] - m[1][2]) / s, s / 4, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s]
    elif m[1][1] > m[2][2]:
        s = math.sqrt(1 + m[1][1] - m[0][0] - m[2][2]) * 2
        q = [(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, s / 4, (m[1][2] + m[2][1]) / s]
    else:
        s = math.sqrt(1 + m[2][2] - m[0][0] - m[1][1]) * 2
        q = [(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, s / 4]
    return q


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def normalize(q):
    n = math.sqrt(dot(q, q))
    return [x / n for x in q]


def quat(inp, out, mapfile, tol="1e-9", slerp_tol="1e-3"):
    tol, slerp_tol = float(tol), float(slerp_tol)
    names, a = read(inp)
    _, b = read(out)
    pos = [float(l.split(",")[1]) for l in open(mapfile).read().split("\n")[1:] if l]
    worst_lerp = worst_slerp = 0.0
    js = joints(names)
    for idx, axes in js:
        qs = []
        for r in a:
            q = quat_of([float(r[c]) for c in idx], axes)
            if qs and dot(q, qs[-1]) < 0:
                q = [-x for x in q]
            qs.append(q)
        for k, p in enumerate(pos):
            i = min(int(math.floor(p)), len(qs) - 1)
            f = p - i
            q0, q1 = qs[i], qs[min(i + 1, len(qs) - 1)]
            want = normalize([(1 - f) * x + f * y for x, y in zip(q0, q1)])
            got = quat_of([float(b[k][c]) for c in idx], axes)
            err = min(math.sqrt(dot([x - y for x, y in zip(got, want)],
                                    [x - y for x, y in zip(got, want)])),
                      math.sqrt(dot([x + y for x, y in zip(got, want)],
                                    [x + y for x, y in zip(got, want)])))
            if err > tol:
                sys.exit("%s frame %d (position %.6f): %.3g from the blend of its neighbours"
                         % (names[idx[0]][0], k, p, err))
            # slerp: the same arc at constant speed
            th = math.acos(max(-1.0, min(1.0, dot(q0, q1))))
            if th > 1e-12:
                sl = [(math.sin((1 - f) * th) * x + math.sin(f * th) * y) / math.sin(th)
                      for x, y in zip(q0, q1)]
                ang = 2 * math.acos(max(-1.0, min(1.0, abs(dot(sl, got)))))
                if ang > slerp_tol:
                    sys.exit("%s frame %d: %.3g rad from the slerp" % (names[idx[0]][0], k, ang))
                worst_slerp = max(worst_slerp, ang)
            worst_lerp = max(worst_lerp, err)
    if not js:
        sys.exit("no joint with three rotation channels")
    print("quat: %d joints x %d frames: blend within %.2g, slerp within %.2g rad"
          % (len(js), len(b), worst_lerp, worst_slerp))


def quatclip(path):
    h = ["HIERARCHY", "ROOT Hips", "{", "\tOFFSET 0.0 0.0 0.0",
         "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",
         "\tJOINT Arm", "\t{", "\t\tOFFSET 1.0 0.0 0.0",
         "\t\tCHANNELS 3 Yrotation Xrotation Zrotation",
         "\t\tEnd Site", "\t\t{", "\t\t\tOFFSET 1.0 0.0 0.0", "\t\t}", "\t}", "}", "MOTION",
         "Frames: 240", "Frame Time: 0.033333"]
    rows = []
    for k in range(240):
        v = [0.01 * k, 10.0, 0.0,
             (7.5 * k + 180) % 360 - 180, 40 * math.sin(k / 15.0), 12.0 * math.cos(k / 7.0),
             (-9.0 * k + 180) % 360 - 180, 80 * math.sin(k / 11.0), 25.0 * math.sin(k / 5.0)]
        rows.append(" ".join("%.12f" % x for x in v))
    open(path, "w", newline="").write("\n".join(h) + "\n" + "\n".join(rows) + "\n")


if __name__ == "__main__":
    cmd, args = sys.argv[1], sys.argv[2:]
    {"interp": interp, "still": still, "spin": spin, "spinclip": spinclip, "quat": quat,
     "quatclip": quatclip}[cmd](*args)
