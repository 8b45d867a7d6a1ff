"""tests/python/test_reparam.py - the Python module (python/reparam) against
the command line and the library: retime gives the CLI's bytes for the
same job, Map.positions is --map, tau and its inverse round-trip, a bad
velocity file raises with FILE:LINE, a chunked Stream equals one call,
two threads at once give the same arrays.

    REPARAM_LIB=build/libreparam.so PYTHONPATH=python REPARAM_CLI=build/reparam \\
        python3 -m pytest tests/python
"""
import os
import subprocess
import threading

import numpy as np
import pytest

import reparam

CLI = os.environ.get("REPARAM_CLI", "build/reparam")
RATE = 48000
RAMP = "0 1\n0.05 1\n0.1 2\n0.15 0.5\n0.2 1\n"


def signal(frames, channels, dtype):
    t = np.arange(frames)[:, None] * (1 + np.arange(channels))[None, :]
    return (0.5 * np.sin(2 * np.pi * 440 * t / RATE)).astype(dtype)


def cli(tmp_path, args, x, raw):
    src = tmp_path / ("in." + raw)
    out = tmp_path / ("out." + raw)
    x.tofile(src)
    subprocess.run([CLI, "--quiet", "--raw", raw, "--rate", str(RATE), "--channels",
                    str(x.shape[1]), *args, str(src), "-t", raw, str(out)], check=True)
    return np.fromfile(out, dtype=x.dtype).reshape(-1, x.shape[1])


@pytest.mark.parametrize("dtype,raw", [(np.float32, "f32"), (np.float64, "f64")])
@pytest.mark.parametrize("kernel", [name for name, _ in reparam.kernels()])
def test_retime_is_the_cli(tmp_path, dtype, raw, kernel):
    vel = tmp_path / "ramp.vel"
    vel.write_text(RAMP)
    x = signal(12000, 2, dtype)
    y = reparam.retime(x, RATE, str(vel), kernel=kernel)
    want = cli(tmp_path, ["-q", kernel, "-v", str(vel)], x, raw)
    assert y.dtype == x.dtype and y.shape == want.shape
    assert y.tobytes() == want.tobytes()


def test_output_mode_and_constants(tmp_path):
    x = signal(9600, 1, np.float32)
    y = reparam.retime(x[:, 0], RATE, "0 1\n0.05 0\n0.08 0\n0.08 -1\n0.12 1\n", mode="output")
    vel = tmp_path / "o.vel"
    vel.write_text("0 1\n0.05 0\n0.08 0\n0.08 -1\n0.12 1\n")
    want = cli(tmp_path, ["-m", "output", "-v", str(vel)], x, "f32")
    assert y.shape == (want.shape[0],) and y.tobytes() == want[:, 0].tobytes()
    half = reparam.retime(x, RATE, 0.5)
    assert half.shape == (19200, 1)
    assert reparam.retime(x, RATE, "0.5").tobytes() == half.tobytes()
    pts = reparam.retime(x, RATE, ([0.0, 0.1], [0.5, 0.5]))
    assert pts.tobytes() == half.tobytes()


def test_positions_are_the_map_file(tmp_path):
    vel = tmp_path / "ramp.vel"
    vel.write_text(RAMP)
    x = signal(12000, 1, np.float32)
    src = tmp_path / "in.f32"
    x.tofile(src)
    mapfile = tmp_path / "map.csv"
    subprocess.run([CLI, "--quiet", "--raw", "f32", "--rate", str(RATE), "--channels", "1",
                    "-v", str(vel), "--map", str(mapfile), str(src)], check=True)
    rows = np.loadtxt(mapfile, delimiter=",", skiprows=1)
    m = reparam.Map(RATE, str(vel), 12000)
    p, h = m.positions()
    assert m.output_length() == rows.shape[0]
    assert np.array_equal(p, rows[:, 1]) and np.array_equal(h, rows[:, 2])


def test_warp_keys_are_the_cli(tmp_path):
    keys = "0 0\n0.1 0.05\n0.15 0.05\n0.25 0.2\n"
    path = tmp_path / "w.keys"
    path.write_text(keys)
    x = signal(12000, 2, np.float64)
    y = reparam.retime(x, RATE, str(path), mode="warp", kernel="sinc")
    want = cli(tmp_path, ["-m", "warp", "-q", "sinc", "-v", str(path)], x, "f64")
    assert y.tobytes() == want.tobytes()
    m = reparam.Map(RATE, keys, 12000, mode="warp")
    assert m.output_length() == int(0.25 * RATE) + 1
    p, _ = m.positions()
    arrays = reparam.Map(RATE, ([0, 0.1, 0.15, 0.25], [0, 0.05, 0.05, 0.2]), 12000, mode="warp")
    assert np.array_equal(arrays.positions()[0], p)
    with pytest.raises(ValueError, match="not after the key before"):
        reparam.Map(RATE, "0 0\n1 1\n1 2\n", 12000, mode="warp")
    # a slope is a velocity: one past 1e6 is refused (it made a kernel
    # a billion frames wide, and a run that did not end)
    with pytest.raises(ValueError, match="warp's slope 1e\\+12 .* out of range"):
        reparam.Map(RATE, ([0, 1e-12], [0, 1.0]), 12000, mode="warp")


def test_out_rate_is_the_cli(tmp_path):
    x = signal(12000, 2, np.float32)
    y = reparam.retime(x, RATE, 1.0595, kernel="sinc", out_rate=44100)
    want = cli(tmp_path, ["-q", "sinc", "-v", "1.0595", "--out-rate", "44100"], x, "f32")
    assert y.tobytes() == want.tobytes()
    with pytest.raises(ValueError, match="source and paper mode"):
        reparam.Map(RATE, 1.0, 100, mode="output", out_rate=44100)


def test_no_antialias_is_the_cli(tmp_path):
    # every 4th frame exactly (120 Hz to 30 fps at v = 1), the CLI's bytes
    x = np.cumsum(np.random.default_rng(7).standard_normal((4001, 3)), axis=0)
    for kernel in ("linear", "cubic"):
        y = reparam.retime(x, 120, 1, kernel=kernel, out_rate=30, antialias=False)
        assert np.array_equal(y, x[::4][:len(y)]) and len(y) == 1000
        want = cli(tmp_path, ["-q", kernel, "-v", "1", "--out-rate", "30", "--no-antialias",
                              "--rate", "120"], x, "f64")
        assert y.tobytes() == want.tobytes()
    assert not np.array_equal(reparam.retime(x, 120, 1, kernel="cubic", out_rate=30), y)


def test_keep_ends_in_output_mode_says_why():
    with pytest.raises(ValueError, match="keep_ends is for source and paper mode"):
        reparam.Map(30, "0 1\n1 0\n", 100, mode="output", keep_ends=True)


def test_integers_and_messages_are_checked():
    # a Python int past 2^63 is refused, not wrapped by ctypes
    x = signal(100, 1, np.float32)
    with pytest.raises(ValueError, match="length 18446744073709551716: give a whole number"):
        reparam.retime(x, RATE, 0.5, length=2**64 + 100)
    m = reparam.Map(RATE, 0.5, 1000)
    for bad in (2**64, -1):
        with pytest.raises(ValueError, match="frames .*: give a whole number"):
            m.output_length(bad)
    with pytest.raises(ValueError, match="first 18446744073709551616"):
        m.positions(2**64, 2)
    assert m.positions(10, 2)[0][0] == 5.0
    # the messages say what is wrong
    with pytest.raises(ValueError, match="velocity file '/no/such.vel': no such file"):
        reparam.Map(RATE, "/no/such.vel", 100)
    with pytest.raises(ValueError, match="rate 0: give the signal's frames a second"):
        reparam.Map(0, 1.0, 100)
    with pytest.raises(ValueError, match="times: give finite numbers"):
        m.tau(float("nan"))
    y = reparam.retime(x, RATE, np.float32(0.5), kernel="linear")
    assert len(y) == 200


def bvh_channels(path):
    """A BVH file's motion rows (float64), its rotation columns, and its
    joints of three rotation columns each (columns in the order written,
    axes from the names): what the command line's reader finds."""
    text = open(path).read()
    head, motion = text.split("MOTION", 1)
    col, angles, joints = 0, [], []
    for line in head.splitlines():
        w = line.split()
        if w and w[0] == "CHANNELS":
            names = w[2:2 + int(w[1])]
            rot = [(col + i, nm[0].upper()) for i, nm in enumerate(names)
                   if nm.lower().endswith("rotation")]
            angles += [c for c, _ in rot]
            if len(rot) == 3:
                joints.append((rot[0][0], rot[1][0], rot[2][0], "".join(a for _, a in rot)))
            col += len(names)
    rows = [l.split() for l in motion.strip().splitlines()[2:] if l.strip()]
    return np.array(rows, dtype=np.float64), angles, joints


@pytest.mark.parametrize("clip", ["cmu_131_01.bvh", "cmu_12_01.bvh"])
def test_angles_and_rotations_are_the_cli(tmp_path, clip):
    # Python's retime with the channel kinds is the command line's BVH run,
    # byte for byte: held channels, angles unwrapped, joints as quaternions
    path = os.path.join("tests", "data", "mocap", clip)
    x, angles, joints = bvh_channels(path)
    rate = 120
    for v, kernel in ((0.5, "cubic"), (1.7, "linear")):
        y = reparam.retime(x, rate, v, kernel=kernel, keep_ends=True, held=True,
                           unwrap=angles, rotations=joints)
        out = tmp_path / "out.f64"
        subprocess.run([CLI, "--quiet", "-q", kernel, "-v", str(v), path, "-t", "f64",
                        str(out)], check=True)
        want = np.fromfile(out, dtype=np.float64).reshape(-1, x.shape[1])
        assert y.shape == want.shape and y.tobytes() == want.tobytes(), \
            f"{clip} at {v}: {np.abs(y - want).max()}"
    # unwrapped, a turn through +-180 is not a spin through 0: every output
    # stays within 10 degrees of 180 (plainly, the middle one is 0)
    a = np.array([170, 175, 179, -179, -175, -170], dtype=np.float64)
    assert np.abs(reparam.retime(a, 30, 0.5, kernel="linear", unwrap=True)).min() >= 170
    assert np.abs(reparam.retime(a, 30, 0.5, kernel="linear")).min() == 0


@pytest.mark.parametrize("clip", ["cmu_131_01.bvh", "cmu_12_01.bvh"])
def test_stream_with_channel_kinds_is_retime(clip):
    # a Stream told the kinds ahead (the held values, the angles' ranges,
    # the joints) gives retime's bytes, so the command line's, in any chunks
    path = os.path.join("tests", "data", "mocap", clip)
    x, angles, joints = bvh_channels(path)
    n, ch = x.shape
    rate, v = 120, 0.7
    want = reparam.retime(x, rate, v, kernel="cubic", keep_ends=True, held=True,
                          unwrap=angles, rotations=joints)
    bits = x.view(np.uint64)   # held as retime finds it: 0.0 and -0.0 differ
    held = {c: x[0, c] for c in range(ch) if np.all(bits[:, c] == bits[0, c])}
    ranges = {c: (360.0, x[:, c].min(), x[:, c].max()) for c in angles}
    s = reparam.Stream(reparam.Map(rate, v, n, keep_ends=True), ch, kernel="cubic",
                       dtype=np.float64, held=held, unwrap=ranges, rotations=joints)
    rng = np.random.default_rng(11)
    pieces, pos = [], 0
    while pos < n:
        k = int(rng.integers(1, 300))
        pieces.append(s.process(x[pos:pos + k], last=pos + k >= n))
        pos += k
    y = np.concatenate(pieces)
    assert y.shape == want.shape and y.tobytes() == want.tobytes()
    # float32 chunks through the same kinds: retime's float32 answer
    x32 = x.astype(np.float32)
    s = reparam.Stream(reparam.Map(rate, v, n, keep_ends=True), ch, kernel="cubic",
                       held={c: float(x32[0, c]) for c in held},
                       unwrap={c: (360.0, float(x32[:, c].min()), float(x32[:, c].max()))
                               for c in angles}, rotations=joints)
    y32 = np.concatenate([s.process(x32[:500]), s.process(x32[500:], last=True)])
    assert y32.dtype == np.float32
    assert y32.tobytes() == reparam.retime(x32, rate, v, kernel="cubic", keep_ends=True,
                                           held=True, unwrap=angles,
                                           rotations=joints).tobytes()
    # unwrapped by default into [-180, 180]: no spin through 0
    a = np.array([170, 175, 179, -179, -175, -170], dtype=np.float64)
    s = reparam.Stream(reparam.Map(30, 0.5, 6), 1, kernel="linear", dtype=np.float64,
                       unwrap=True)
    assert np.abs(s.process(a, last=True)).min() >= 170
    with pytest.raises(ValueError, match="held: a stream cannot see ahead"):
        reparam.Stream(reparam.Map(30, 0.5, 6), 1, held=True)
    with pytest.raises(ValueError, match="period -1"):
        reparam.Stream(reparam.Map(30, 0.5, 6), 1, unwrap={0: -1})


def test_quaternion_columns_and_open_ranges():
    # quaternion columns: each frame on the side of the one before (by
    # negation), resampled, written unit: the model's arrays bit for bit
    n = 300
    h = 0.03 * np.arange(n)
    q = np.stack([np.cos(h), 0.6 * np.sin(h), 0.0 * h, 0.8 * np.sin(h)], axis=1)
    q[1::3] *= -1                      # files flip the sign: q and -q are one rotation
    x = np.hstack([np.arange(n, dtype=np.float64)[:, None], q])
    model = x.copy()
    for i in range(1, n):
        if np.dot(model[i, 1:], model[i - 1, 1:]) < 0:
            model[i, 1:] = -model[i, 1:]
    want = reparam.retime(model, 30, 0.5, kernel="cubic")
    want[:, 1:] /= np.sqrt(np.sum(want[:, 1:] ** 2, axis=1))[:, None]
    y = reparam.retime(x, 30, 0.5, kernel="cubic", quaternions=[(1, 2, 3, 4)])
    assert y.tobytes() == want.tobytes()
    s = reparam.Stream(reparam.Map(30, 0.5, n), 5, kernel="cubic", dtype=np.float64,
                       quaternions=[(1, 2, 3, 4)])
    assert np.concatenate([s.process(x[:100]), s.process(x[100:], last=True)]).tobytes() \
        == want.tobytes()
    with pytest.raises(ValueError, match="quaternions: a column given twice"):
        reparam.retime(x, 30, 0.5, quaternions=[(1, 2, 3, 1)])
    # an angle with open sides stays unwrapped (a drawn curve goes on
    # turning); with its input's range it is wrapped back
    a = np.array([170, 175, 179, -179, -175, -170], dtype=np.float64)
    open_ = reparam.retime(a, 30, 1, kernel="linear", unwrap={0: (360, -np.inf, np.inf)})
    assert np.array_equal(open_, [170, 175, 179, 181, 185, 190])
    assert np.array_equal(reparam.retime(a, 30, 1, kernel="linear", unwrap=True), a)
    with pytest.raises(ValueError, match="the range"):
        reparam.retime(a, 30, 1, unwrap={0: (360, 1, 0)})


def test_full_scale_gives_finite_output():
    # a square wave at the type's largest value: every output finite
    # (float: held at +-FLT_MAX; double: the input held at +-2^1000)
    for dtype in (np.float32, np.float64):
        big = np.finfo(dtype).max
        x = np.where((np.arange(48000) // 37) % 2 == 1, big, -big).astype(dtype)
        for kernel in ("sinc", "cubic"):
            y = reparam.retime(x, RATE, 0.7, kernel=kernel)
            s = reparam.Stream(reparam.Map(RATE, 0.7, len(x)), 1, kernel=kernel, dtype=dtype)
            ys = np.concatenate([s.process(x[:1000]), s.process(x[1000:], last=True)])
            assert np.isfinite(y).all() and ys.tobytes() == y.tobytes(), (dtype, kernel)


@pytest.mark.parametrize("clip", ["cmu_131_01.bvh", "cmu_12_01.bvh"])
def test_bvh_read_retime_write_is_the_cli(tmp_path, clip):
    # a BVH clip through the library's reader, retimed, written: the
    # command line's file byte for byte (v = 1, a slow-down, a speed-up, a
    # rate change)
    path = os.path.join("tests", "data", "mocap", clip)
    c = reparam.read_bvh(path)
    x, angles, joints = bvh_channels(path)
    assert c.frames.tobytes() == x.tobytes() and c.rate == 120
    assert c.angles == angles and c.joints == joints and len(c.names) == x.shape[1]
    for v, extra in ((1, []), (0.5, []), (1.7, ["-q", "linear"]), (0.8, ["--out-rate", "30"])):
        kernel = "linear" if "linear" in extra else None
        out_rate = 30.0 if "--out-rate" in extra else None
        ours = tmp_path / "py.bvh"
        c.write(ours, c.retime(v, kernel=kernel, out_rate=out_rate), out_rate=out_rate)
        cli = tmp_path / "cli.bvh"
        subprocess.run([CLI, "--quiet", "-v", str(v), *extra, path, str(cli)], check=True)
        assert ours.read_bytes() == cli.read_bytes(), f"{clip} at {v} {extra}"
    c.write(tmp_path / "same.bvh")
    subprocess.run([CLI, "--quiet", "-v", "1", path, str(tmp_path / "cli1.bvh")], check=True)
    assert (tmp_path / "same.bvh").read_bytes() == (tmp_path / "cli1.bvh").read_bytes()
    assert not [p for p in os.listdir(tmp_path) if ".tmp-" in p]


def test_bvh_errors_name_the_place(tmp_path):
    bad = tmp_path / "bad.bvh"
    bad.write_text("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition "
                   "Zposition\n}\nMOTION\nFrames: 2\nFrame Time: 0.0083333\n1 2 3\n4 x 6\n")
    with pytest.raises(ValueError, match=r"bad\.bvh:11: 'x' is not a number \(frame 2, "
                       r"channel Hips\.Yposition\)"):
        reparam.read_bvh(bad)
    with pytest.raises(OSError, match="no/such.bvh"):
        reparam.read_bvh(tmp_path / "no" / "such.bvh")
    c = reparam.read_bvh(os.path.join("tests", "data", "mocap", "cmu_131_01.bvh"))
    with pytest.raises(ValueError, match="frames of shape"):
        c.write(tmp_path / "o.bvh", np.zeros((3, 2)))
    with pytest.raises(OSError, match="no/dir/o.bvh"):
        c.write(tmp_path / "no" / "dir" / "o.bvh")


def test_tau_round_trip():
    m = reparam.Map(RATE, RAMP, 48000)
    s = np.linspace(0, 0.99, 500)
    back = m.source(m.tau(s))
    assert np.max(np.abs(back - s)) < 1e-9
    assert abs(m.source(m.tau(0.123)) - 0.123) < 1e-9
    regions = m.regions()
    assert regions and {"start", "end", "delta_r", "out_frames"} <= set(regions[0])


def test_errors_name_the_place(tmp_path):
    bad = tmp_path / "bad.vel"
    bad.write_text("0 1\n0.1 -3\n")
    with pytest.raises(ValueError, match=r"bad\.vel:2: velocity -3 is out of range"):
        reparam.retime(signal(100, 1, np.float32), RATE, str(bad))
    with pytest.raises(ValueError, match="float32 or float64"):
        reparam.retime(np.zeros(10, dtype=np.int16), RATE, 1)
    names = [name for name, _ in reparam.kernels()]
    with pytest.raises(ValueError, match="kernel 'best': use " + ", ".join(names[:-1]) +
                       " or " + names[-1]):
        reparam.retime(signal(100, 1, np.float32), RATE, 1, kernel="best")
    with pytest.raises(ValueError, match="mode"):
        reparam.Map(RATE, 1, 10, mode="sideways")


def test_stream_in_chunks_is_one_call():
    x = signal(30000, 3, np.float64)
    m = reparam.Map(RATE, RAMP, 30000)
    whole = reparam.retime(x, RATE, RAMP, kernel="sinc")
    s = reparam.Stream(m, 3, kernel="sinc", dtype=np.float64)
    rng = np.random.default_rng(7)
    pieces, pos = [], 0
    while pos < 30000:
        n = int(rng.integers(1, 5000))
        chunk = x[pos:pos + n]
        pos += chunk.shape[0]
        pieces.append(s.process(chunk, last=pos >= 30000))
    y = np.concatenate(pieces)
    assert y.tobytes() == whole.tobytes()


def test_threads_give_the_same_arrays():
    x = signal(96000, 2, np.float32)
    want = reparam.retime(x, RATE, RAMP, kernel="sinc")
    got = [None, None]

    def job(i):
        got[i] = reparam.retime(x, RATE, RAMP, kernel="sinc")

    threads = [threading.Thread(target=job, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(g.tobytes() == want.tobytes() for g in got)


def test_kernels_are_the_cli_list():
    # the library's list, as the command line's --help shows it
    help_text = subprocess.run([CLI, "--help"], capture_output=True, text=True).stdout
    listed = help_text.split("Kernels (-q):\n", 1)[1].split("\n\n", 1)[0].splitlines()
    assert [line.split()[0] for line in listed] == [name for name, _ in reparam.kernels()]
    assert all(summary for _, summary in reparam.kernels())


def test_help_answers():
    assert "velocity" in reparam.retime.__doc__ and "float32" in reparam.retime.__doc__
    assert reparam.version().count(".") == 2
