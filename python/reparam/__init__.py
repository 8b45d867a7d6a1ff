"""reparam: retime sampled signals by a velocity curve, over the C library.

    import reparam
    y = reparam.retime(x, 48000, 0.5)            # half speed: twice the frames

``x`` is a float32 or float64 array of shape (frames,) or (frames,
channels); the result has the same dtype and channel count. The velocity
is a number (a constant speed), a path to a velocity file, velocity-file
text ("TIME VELOCITY" lines), or a pair of arrays (times in seconds,
velocities). Errors raise ValueError with the library's message (FILE:LINE
for a velocity file). The C code runs without the GIL (ctypes releases
it), so threads overlap.

Also here: Map (the time map: output length, positions, source time <->
output time, the regions), Stream (chunked input), and read_bvh (a BVH
clip through the library's reader: its frames, rate and joints, retimed
as the command line retimes it, written back in the file's own format). The library's rules
are in the repository's doc/guide.md and doc/DESIGN.md.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import math
import os
from typing import Optional, Sequence, Tuple, Union

import numpy as np

__all__ = ["retime", "Map", "Stream", "Clip", "read_bvh", "kernels", "version"]

# ---- the library ----------------------------------------------------------


def _find_library() -> str:
    """The shared library: REPARAM_LIB, then the package's own copy (pip
    install), then the repository's build/ (a checkout)."""
    env = os.environ.get("REPARAM_LIB")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    for cand in (os.path.join(here, "libreparam.so"),
                 os.path.join(here, "..", "..", "build", "libreparam.so")):
        if os.path.exists(cand):
            return cand
    found = ctypes.util.find_library("reparam")
    if found:
        return found
    raise ImportError("reparam: libreparam.so not found (pip install . from the "
                      "repository, make lib, or set REPARAM_LIB)")


_lib = ctypes.CDLL(_find_library())

_c_int_p = ctypes.POINTER(ctypes.c_int)
_c_double_p = ctypes.POINTER(ctypes.c_double)
_c_size_p = ctypes.POINTER(ctypes.c_size_t)


class _Config(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_size_t), ("mode", ctypes.c_int),
                ("curve", ctypes.c_int), ("rate", ctypes.c_double),
                ("frames", ctypes.c_longlong), ("rescale", ctypes.c_int),
                ("length", ctypes.c_longlong)]


class _KernelInfo(ctypes.Structure):
    _fields_ = [("id", ctypes.c_int), ("name", ctypes.c_char_p), ("summary", ctypes.c_char_p),
                ("support", ctypes.c_double)]


class _Region(ctypes.Structure):
    _fields_ = [("start", ctypes.c_double), ("end", ctypes.c_double),
                ("frames_in", ctypes.c_longlong), ("delta_c", ctypes.c_double),
                ("delta_n", ctypes.c_double), ("delta_r", ctypes.c_double),
                ("out_frames", ctypes.c_double), ("out_source", ctypes.c_double),
                ("out_paper", ctypes.c_double)]


def _fn(name, res, *args):
    f = getattr(_lib, name)
    f.restype = res
    f.argtypes = list(args)
    return f


_vp = ctypes.c_void_p
_version = _fn("rp_version", ctypes.c_char_p)
_strerror = _fn("rp_strerror", ctypes.c_char_p, ctypes.c_int)
_config_init = _fn("rp_map_config_init", None, ctypes.POINTER(_Config))
_map_new = _fn("rp_map_new", _vp, ctypes.POINTER(_Config), _c_int_p)
_map_free = _fn("rp_map_free", None, _vp)
_map_load_file = _fn("rp_map_load_file", ctypes.c_int, _vp, ctypes.c_char_p)
_set_output_rate = _fn("rp_map_set_output_rate", ctypes.c_int, _vp, ctypes.c_double)
_set_antialias = _fn("rp_map_set_antialias", ctypes.c_int, _vp, ctypes.c_int)
_warp_load_file = _fn("rp_map_load_warp_file", ctypes.c_int, _vp, ctypes.c_char_p)
_warp_load_string = _fn("rp_map_load_warp_string", ctypes.c_int, _vp, ctypes.c_char_p,
                        ctypes.c_char_p)
_warp_set = _fn("rp_map_set_warp", ctypes.c_int, _vp, _c_double_p, _c_double_p,
                ctypes.c_size_t)
_map_load_string = _fn("rp_map_load_string", ctypes.c_int, _vp, ctypes.c_char_p,
                       ctypes.c_char_p)
_map_set_points = _fn("rp_map_set_points", ctypes.c_int, _vp, _c_double_p, _c_double_p,
                      ctypes.c_size_t)
_map_error = _fn("rp_map_error", ctypes.c_char_p, _vp)
_map_output_length = _fn("rp_map_output_length", ctypes.c_longlong, _vp, ctypes.c_longlong)
_map_positions = _fn("rp_map_positions", None, _vp, ctypes.c_longlong, ctypes.c_size_t,
                     _c_double_p, _c_double_p)
_map_to_output = _fn("rp_map_to_output", ctypes.c_int, _vp, _c_double_p, ctypes.c_size_t,
                     _c_double_p, ctypes.c_int)
_map_to_source = _fn("rp_map_to_source", ctypes.c_int, _vp, _c_double_p, ctypes.c_size_t,
                     _c_double_p, ctypes.c_int)
_region_count = _fn("rp_map_region_count", ctypes.c_size_t, _vp)
_region = _fn("rp_map_region", ctypes.c_int, _vp, ctypes.c_size_t, ctypes.POINTER(_Region))
_kernel_from_name = _fn("rp_kernel_from_name", ctypes.c_int, ctypes.c_char_p, _c_int_p)
_kernel_count = _fn("rp_kernel_count", ctypes.c_size_t)
_kernel_info_at = _fn("rp_kernel_info_at", ctypes.c_int, ctypes.c_size_t,
                      ctypes.POINTER(_KernelInfo))
_retime = {np.dtype(np.float32): _fn("rp_retime", ctypes.c_int, _vp, ctypes.c_int, ctypes.c_int,
                                     _vp, ctypes.c_size_t, _vp, ctypes.c_size_t, _c_size_p),
           np.dtype(np.float64): _fn("rp_retime_double", ctypes.c_int, _vp, ctypes.c_int,
                                     ctypes.c_int, _vp, ctypes.c_size_t, _vp, ctypes.c_size_t,
                                     _c_size_p)}
_ch_new = _fn("rp_channels_new", _vp, ctypes.c_int)
_ch_free = _fn("rp_channels_free", None, _vp)
_ch_angle = _fn("rp_channels_set_angle", ctypes.c_int, _vp, ctypes.c_int, ctypes.c_double,
                ctypes.c_double, ctypes.c_double)
_ch_held = _fn("rp_channels_set_held", ctypes.c_int, _vp, ctypes.c_int, ctypes.c_double)
_ch_rot = _fn("rp_channels_set_rotations", ctypes.c_int, _vp, ctypes.c_int, _c_int_p,
              ctypes.c_char_p)
_ch_quats = _fn("rp_channels_set_quaternions", ctypes.c_int, _vp, ctypes.c_int, _c_int_p)
_ch_wide = _fn("rp_channels_wide", ctypes.c_int, _vp)
_ch_in = _fn("rp_channels_in", None, _vp, _vp, ctypes.c_long, ctypes.c_int)
_ch_expand = _fn("rp_channels_expand", None, _vp, _c_double_p, _c_double_p, ctypes.c_long)
_ch_reduce = _fn("rp_channels_reduce", None, _vp, _vp, _vp, ctypes.c_long, ctypes.c_int)
_ch_out = _fn("rp_channels_out", None, _vp, _vp, ctypes.c_long, ctypes.c_int)
_stream_new = _fn("rp_stream_new", _vp, _vp, ctypes.c_int, ctypes.c_int, ctypes.c_int, _c_int_p)
_stream_free = _fn("rp_stream_free", None, _vp)
_stream_process = {
    np.dtype(np.float32): _fn("rp_stream_process", ctypes.c_int, _vp, _vp, ctypes.c_size_t,
                              _c_size_p, _vp, ctypes.c_size_t, _c_size_p, ctypes.c_int),
    np.dtype(np.float64): _fn("rp_stream_process_double", ctypes.c_int, _vp, _vp,
                              ctypes.c_size_t, _c_size_p, _vp, ctypes.c_size_t, _c_size_p,
                              ctypes.c_int)}

_MODES = {"source": 0, "output": 1, "paper": 2, "warp": 1}  # warp keys: an output-mode map
_CURVES = {"linear": 0, "smooth": 1}
_KERNEL_DEFAULT = -1
_SAMPLE = {np.dtype(np.float32): 0, np.dtype(np.float64): 1}
_UNIT_SECONDS = 1


def version() -> str:
    """The library's version."""
    return _version().decode()


def _err(code: int) -> str:
    return _strerror(code).decode()


def kernels() -> list:
    """The library's kernels, in its order: a list of (name, summary)
    pairs, the names that ``kernel=`` takes (the command line's -q)."""
    out = []
    info = _KernelInfo()
    for i in range(_kernel_count()):
        if _kernel_info_at(i, ctypes.byref(info)) == 0:
            out.append((info.name.decode(), info.summary.decode()))
    return out


_I64_MAX = (1 << 63) - 1


def _whole(value, what: str, lo: int = 0, hi: int = _I64_MAX) -> int:
    """value as a Python int in [lo, hi], or ValueError naming `what`:
    before ctypes, which would wrap an int past 2^63 silently."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        if isinstance(value, (float, np.floating)) and float(value).is_integer():
            value = int(value)
        else:
            raise ValueError(f"{what} {value!r}: give a whole number")
    v = int(value)
    if not lo <= v <= hi:
        raise ValueError(f"{what} {v}: give a whole number from {lo} to {hi}")
    return v


def _kernel(kernel: Optional[str]) -> int:
    if kernel is None:
        return _KERNEL_DEFAULT
    k = ctypes.c_int()
    if not isinstance(kernel, str) or _kernel_from_name(kernel.encode(), ctypes.byref(k)) != 0:
        names = [n for n, _ in kernels()]
        raise ValueError(f"kernel {kernel!r}: use {', '.join(names[:-1])} or {names[-1]}")
    return k.value


Velocity = Union[float, int, str, "os.PathLike[str]", Tuple[Sequence[float], Sequence[float]]]

# ---- the map --------------------------------------------------------------


class Map:
    """The time map of a velocity curve over an input of `frames` frames
    at `rate` Hz (frames may be None: unknown; then % times and the
    rescales are refused, as in the library).

    mode: "source" (the curve over the source timeline), "output" (over
    the output's time: 0 holds a frame, < 0 plays backwards), "paper", or
    "warp": the velocity is warp keys instead, output time -> source time
    (a path, "OUTPUT_TIME SOURCE_TIME" text, or a pair of arrays in
    seconds: output times, source times);
    curve: "linear" or "smooth"; keep_ends: the output's last frame on the
    input's last (source and paper mode: an output-mode curve or warp keys
    say themselves where the output ends); length (frames) or duration
    (seconds): scale the map to that output length; out_rate: the output
    at that frame rate (source and paper mode; the command line's
    --out-rate); antialias=False: the kernel never widens where time is
    compressed, so an integral step reads captured frames exactly (the
    command line's --no-antialias).
    """

    def __init__(self, rate: float, velocity: Velocity, frames: Optional[int] = None, *,
                 mode: str = "source", curve: str = "linear", keep_ends: bool = False,
                 length: Optional[int] = None, duration: Optional[float] = None,
                 out_rate: Optional[float] = None, antialias: bool = True) -> None:
        if mode not in _MODES:
            raise ValueError(f"mode {mode!r}: use source, output, paper or warp")
        if keep_ends and mode in ("output", "warp"):
            raise ValueError(f"keep_ends is for source and paper mode: a {mode}-mode map "
                             "says itself where the output ends (leave keep_ends off)")
        if curve not in _CURVES:
            raise ValueError(f"curve {curve!r}: use linear or smooth")
        if length is not None and duration is not None:
            raise ValueError("give length or duration, not both")
        cfg = _Config()
        _config_init(ctypes.byref(cfg))
        cfg.mode = _MODES[mode]
        cfg.curve = _CURVES[curve]
        cfg.rate = float(rate)
        if not (isinstance(rate, (int, float, np.integer, np.floating)) and
                not isinstance(rate, bool) and math.isfinite(float(rate)) and float(rate) > 0):
            raise ValueError(f"rate {rate!r}: give the signal's frames a second, above 0")
        cfg.frames = -1 if frames is None else _whole(frames, "frames")
        if duration is not None:
            length = int(round(float(duration) * float(rate)))
        if keep_ends:
            cfg.rescale = 2
            cfg.length = 0 if length is None else _whole(length, "length", 1)
        elif length is not None:
            cfg.rescale = 1
            cfg.length = _whole(length, "length", 1)
        err = ctypes.c_int()
        self._m = _map_new(ctypes.byref(cfg), ctypes.byref(err))
        if not self._m:
            raise ValueError(f"map: {_err(err.value)}")
        self.rate = float(rate)
        self.frames = frames
        self.warp = mode == "warp"
        if out_rate is not None and _set_output_rate(self._m, float(out_rate)) != 0:
            raise ValueError(_map_error(self._m).decode())
        if not antialias:
            _set_antialias(self._m, 0)
        self._load(velocity)

    def _load(self, velocity: Velocity) -> None:
        if self.warp:
            self._load_warp(velocity)
            return
        if isinstance(velocity, tuple) and len(velocity) == 2:
            t = np.ascontiguousarray(velocity[0], dtype=np.float64) * self.rate
            v = np.ascontiguousarray(velocity[1], dtype=np.float64)
            if t.shape != v.shape or t.ndim != 1:
                raise ValueError("velocity arrays: times and velocities of one length")
            rc = _map_set_points(self._m, t.ctypes.data_as(_c_double_p),
                                 v.ctypes.data_as(_c_double_p), t.size)
        elif isinstance(velocity, (int, float, np.integer, np.floating)) and \
                not isinstance(velocity, (bool, np.bool_)):
            rc = _map_load_string(self._m, f"0 {float(velocity)!r}\n".encode(), b"velocity")
        elif isinstance(velocity, (str, os.PathLike)):
            text = os.fspath(velocity)
            try:
                rc = _map_load_string(self._m, f"0 {float(text)!r}\n".encode(), b"velocity")
            except ValueError:
                if "\n" not in text and os.path.exists(text):
                    rc = _map_load_file(self._m, text.encode())
                elif isinstance(velocity, os.PathLike) or not text.split() or \
                        len(text.split()) == 1:
                    # one word that is neither a number nor a file: a path
                    # that is not there (curve text has a time and a speed)
                    raise ValueError(f"velocity file {text!r}: no such file")
                else:
                    rc = _map_load_string(self._m, text.encode(), b"<string>")
        else:
            raise ValueError("velocity: a number, a path, velocity-file text, or "
                             "(times, velocities)")
        if rc != 0:
            msg = _map_error(self._m).decode() or _err(rc)
            raise ValueError(msg)

    def _load_warp(self, keys) -> None:
        if isinstance(keys, tuple) and len(keys) == 2:
            t = np.ascontiguousarray(keys[0], dtype=np.float64) * self.rate
            s = np.ascontiguousarray(keys[1], dtype=np.float64) * self.rate
            if t.shape != s.shape or t.ndim != 1:
                raise ValueError("warp keys: output times and source times of one length")
            rc = _warp_set(self._m, t.ctypes.data_as(_c_double_p),
                           s.ctypes.data_as(_c_double_p), t.size)
        elif isinstance(keys, (str, os.PathLike)):
            text = os.fspath(keys)
            if "\n" not in text and os.path.exists(text):
                rc = _warp_load_file(self._m, text.encode())
            else:
                rc = _warp_load_string(self._m, text.encode(), b"<string>")
        else:
            raise ValueError("warp keys: a path, OUTPUT_TIME SOURCE_TIME text, or "
                             "(output times, source times)")
        if rc != 0:
            raise ValueError(_map_error(self._m).decode() or _err(rc))

    def __del__(self) -> None:
        m = getattr(self, "_m", None)
        if m:
            _map_free(m)
            self._m = None

    def output_length(self, frames: Optional[int] = None) -> int:
        """The output frames for an input of `frames` (default: the map's)."""
        n = self.frames if frames is None else frames
        if n is None:
            raise ValueError("output_length needs the input's frames")
        m = _map_output_length(self._m, _whole(n, "frames"))
        if m < 0:
            raise ValueError("the output length does not fit 2^63 frames")
        return int(m)

    def positions(self, first: int = 0, count: Optional[int] = None
                  ) -> Tuple[np.ndarray, np.ndarray]:
        """p(k) and h(k) = p'(k) for output frames first .. first + count - 1
        (count default: to the output's end), in input frames."""
        first = _whole(first, "first", -_I64_MAX, _I64_MAX)
        if count is None:
            count = self.output_length() - first
        count = _whole(count, "count", 0, _I64_MAX - max(first, 0))
        p = np.empty(max(count, 0))
        h = np.empty(max(count, 0))
        if count > 0:
            _map_positions(self._m, int(first), int(count), p.ctypes.data_as(_c_double_p),
                           h.ctypes.data_as(_c_double_p))
        return p, h

    def _convert(self, f, times) -> np.ndarray:
        t = np.array(times, dtype=np.float64, ndmin=1, copy=True)
        if not np.all(np.isfinite(t)):
            raise ValueError("times: give finite numbers of seconds (not nan or inf)")
        rc = f(self._m, t.ctypes.data_as(_c_double_p), t.size, t.ctypes.data_as(_c_double_p),
               _UNIT_SECONDS)
        if rc != 0:
            raise ValueError(_err(rc))
        return t if np.ndim(times) else t[0]

    def tau(self, source_seconds):
        """Output time (s) of source time(s) (s): where an event lands."""
        return self._convert(_map_to_output, source_seconds)

    def source(self, output_seconds):
        """Source time (s) of output time(s) (s): tau's inverse."""
        return self._convert(_map_to_source, output_seconds)

    def regions(self) -> list:
        """The region table of `reparam --regions`: one dict a region."""
        out = []
        r = _Region()
        for i in range(_region_count(self._m)):
            _region(self._m, i, ctypes.byref(r))
            out.append({name: getattr(r, name) for name, _ in _Region._fields_})
        return out


# ---- whole arrays and streams ----------------------------------------------


def _frames_channels(x: np.ndarray) -> Tuple[np.ndarray, int]:
    if x.dtype not in _SAMPLE:
        raise ValueError(f"samples of {x.dtype}: give float32 or float64")
    if x.ndim == 1:
        return np.ascontiguousarray(x), 1
    if x.ndim == 2:
        return np.ascontiguousarray(x), x.shape[1]
    raise ValueError("samples of shape (frames,) or (frames, channels)")


class _Channels:
    """The library's channel plan (rp_channels) for ch columns: held
    [(column, value)], angles [(column, period, lo, hi)] (a held column is
    not made an angle), rotations [(i, j, k, "ZXY")], quaternions [(w, x,
    y, z) columns], set in the library's order."""

    def __init__(self, ch: int, held, angles, rotations, quaternions=None) -> None:
        self._p = _ch_new(ch)
        if not self._p:
            raise ValueError(f"channels: {ch} columns, or out of memory")
        self.ch = ch
        try:
            for c, v in held:
                _ch_held(self._p, c, v)
            for c, period, lo, hi in angles:
                if _kind(self, c) == 0 and _ch_angle(self._p, c, period, lo, hi) != 0:
                    raise ValueError(f"unwrap: channel {c}: its values or range [{lo!r}, "
                                     f"{hi!r}] are not numbers")
            self._rotations(rotations)
            self._quaternions(quaternions)
        except Exception:
            _ch_free(self._p)
            self._p = None
            raise

    def _rotations(self, rotations) -> None:
        if not rotations:
            return
        idx, axes = [], ""
        for joint in rotations:
            if len(joint) != 4 or not isinstance(joint[3], str) or len(joint[3]) != 3 or \
                    set(joint[3].upper()) - set("XYZ"):
                raise ValueError(f"rotations: {joint!r}: give (channel, channel, channel, "
                                 "axes) of one joint, axes such as 'ZXY'")
            idx += [_whole(c, "rotations: channel", 0, self.ch - 1) for c in joint[:3]]
            axes += joint[3].upper()
        arr = (ctypes.c_int * len(idx))(*idx)
        if _ch_rot(self._p, len(rotations), arr, axes.encode()) != 0:
            raise ValueError("rotations: a channel out of range, or out of memory")

    def _quaternions(self, groups) -> None:
        if not groups:
            return
        idx = []
        for g in groups:
            if len(g) != 4:
                raise ValueError(f"quaternions: {g!r}: give the four columns of one rotation")
            idx += [_whole(c, "quaternions: channel", 0, self.ch - 1) for c in g]
        arr = (ctypes.c_int * len(idx))(*idx)
        if _ch_quats(self._p, len(groups), arr) != 0:
            raise ValueError("quaternions: a column given twice, or also held, an angle or an "
                             "Euler joint's")

    def wide(self) -> int:
        return _ch_wide(self._p)

    def __del__(self) -> None:
        if getattr(self, "_p", None):
            _ch_free(self._p)
            self._p = None


def _columns(which, ch: int, what: str) -> list:
    cols = range(ch) if which is True else which
    return [_whole(c, f"{what}: channel", 0, ch - 1) for c in cols]


def _period(c: int, period) -> float:
    try:
        p = float(period)
    except (TypeError, ValueError):
        p = math.nan
    if not (p > 0 and math.isfinite(p)):
        raise ValueError(f"unwrap: channel {c}'s period {period!r}: give one above 0")
    return p


def _plan_of_data(a: np.ndarray, held, unwrap, rotations, quaternions=None) -> _Channels:
    """retime's plan: held columns are those constant over a (bit for bit:
    0.0 and -0.0 differ), an angle's range is its input's."""
    n, ch = a.shape
    values = []
    if held:
        for c in _columns(held, ch, "held"):
            col = np.ascontiguousarray(a[:, c]).view(np.uint64)
            if np.all(col == col[0]):
                values.append((c, float(a[0, c])))
    angles = _angles(unwrap, ch, lambda c, p: (float(np.min(a[:, c])), float(np.max(a[:, c]))))
    return _Channels(ch, values, angles, rotations, quaternions)


def _angles(unwrap, ch: int, default) -> list:
    """unwrap's angles, [(column, period, lo, hi)]: True or columns (360),
    {column: period} or {column: (period, lo, hi)}; default(c, period)
    gives the range where only a period is given."""
    if unwrap is None or unwrap is False:
        return []
    spec = unwrap.items() if isinstance(unwrap, dict) else \
        ((c, 360.0) for c in _columns(unwrap, ch, "unwrap"))
    out = []
    for c, form in spec:
        c = _whole(c, "unwrap: channel", 0, ch - 1)
        if isinstance(form, (tuple, list)):
            out.append(_angle_form(c, form))
        else:
            period = _period(c, form)
            out.append((c, period) + tuple(default(c, period)))
    return out


def _angle_form(c: int, form) -> tuple:
    """(period, lo, hi) of channel c: outputs wrapped back into [lo, hi];
    -inf or inf for a side with no bound (outputs past it stay unwrapped)."""
    if len(form) != 3:
        raise ValueError(f"unwrap: channel {c}: give a period or (period, lo, hi)")
    lo, hi = float(form[1]), float(form[2])
    if not (lo <= hi and lo < math.inf and hi > -math.inf):
        raise ValueError(f"unwrap: channel {c}: the range [{lo!r}, {hi!r}]: give lo <= hi")
    return (c, _period(c, form[0]), lo, hi)


def _plan_declared(ch: int, held, unwrap, rotations, quaternions=None) -> _Channels:
    """Stream's plan, declared before the input comes: held {column:
    value}; unwrap True or columns (degrees, wrapped back into [-180,
    180]), or {column: period} (into [-period/2, period/2]) or {column:
    (period, lo, hi)}."""
    values = []
    if held:
        if not isinstance(held, dict):
            raise ValueError("held: a stream cannot see ahead: give {channel: value}")
        for c, v in held.items():
            c = _whole(c, "held: channel", 0, ch - 1)
            v = float(v)
            if not math.isfinite(v):
                raise ValueError(f"held: channel {c}'s value {v!r} is not finite")
            values.append((c, v))
    angles = _angles(unwrap, ch, lambda c, p: (-p / 2, p / 2))
    return _Channels(ch, values, angles, rotations, quaternions)


_ch_kind = _fn("rp_channels_kind", ctypes.c_int, _vp, ctypes.c_int)


def _kind(plan: "_Channels", c: int) -> int:
    return _ch_kind(plan._p, c)


def retime(x: np.ndarray, rate: float, velocity: Velocity, *, mode: str = "source",
           kernel: Optional[str] = None, curve: str = "linear", keep_ends: bool = False,
           length: Optional[int] = None, duration: Optional[float] = None,
           out_rate: Optional[float] = None, antialias: bool = True, held=None,
           unwrap=None, rotations=None, quaternions=None) -> np.ndarray:
    """Retime x (float32 or float64, (frames,) or (frames, channels)) at
    `rate` Hz by `velocity`: a number, a path, velocity-file text, or
    (times in s, velocities). kernel: linear, cubic, lanczos3, sinc or
    sinc-best (default: sinc at 8 kHz and above, cubic below);
    antialias=False: the command line's --no-antialias.

    Channels that are not plain numbers, as the command line takes a BVH
    clip (the library's rp_channels; x is then worked in float64):
    unwrap: True (every column) or the columns that are angles, of period
    360, or a dict {column: period or (period, lo, hi)}: unwrapped as
    read, wrapped back into their input's range (or [lo, hi]; -inf and inf
    leave that side unwrapped); held: True or columns: those constant over
    the input come out as that value, bit for bit; rotations: joints of
    three Euler angle columns in degrees, (i, j, k, "ZXY") each in the
    order the rotations apply, resampled as quaternions (the short way);
    quaternions: groups of four columns that are a rotation's quaternion,
    each frame read on the side of the one before, written unit.

    Returns a new array of the same dtype: the command line's bytes for the
    same job.
    """
    x = np.asarray(x)
    a, ch = _frames_channels(x)
    n = a.shape[0]
    m = Map(rate, velocity, n, mode=mode, curve=curve, keep_ends=keep_ends, length=length,
            duration=duration, out_rate=out_rate, antialias=antialias)
    M = m.output_length()
    if held or (unwrap is not None and unwrap is not False) or rotations or quaternions:
        return _retime_channels(x, a, n, ch, m, M, kernel, held, unwrap, rotations, quaternions)
    y = np.empty((M, ch) if x.ndim == 2 else (M,), dtype=a.dtype)
    made = ctypes.c_size_t()
    rc = _retime[a.dtype](m._m, ch, _kernel(kernel), a.ctypes.data, n, y.ctypes.data, M,
                          ctypes.byref(made))
    if rc != 0:
        raise ValueError(f"retime: {_err(rc)}")
    return y


def _retime_channels(x, a, n, ch, m, M, kernel, held, unwrap, rotations, quaternions):
    """retime through a channel plan: the command line's pump, in order:
    in (unwrap), expand (the joints' quaternions), the stream over the wide
    channels, reduce (the angles from the quaternions), out (wrap, held)."""
    d = np.ascontiguousarray(a.reshape(n, ch), dtype=np.float64).copy()
    plan = _plan_of_data(d, held, unwrap, rotations, quaternions)
    W = plan.wide()
    _ch_in(plan._p, d.ctypes.data, n, 1)
    wide = np.empty((n, W), dtype=np.float64)
    _ch_expand(plan._p, d.ctypes.data_as(_c_double_p), wide.ctypes.data_as(_c_double_p), n)
    yw = np.empty((M, W), dtype=np.float64)
    made = ctypes.c_size_t()
    rc = _retime[np.dtype(np.float64)](m._m, W, _kernel(kernel), wide.ctypes.data, n,
                                        yw.ctypes.data, M, ctypes.byref(made))
    if rc != 0:
        raise ValueError(f"retime: {_err(rc)}")
    y = np.empty((M, ch), dtype=np.float64)
    _ch_reduce(plan._p, yw.ctypes.data, y.ctypes.data, M, 1)
    _ch_out(plan._p, y.ctypes.data, M, 1)
    y = y.astype(x.dtype, copy=False)
    return y if x.ndim == 2 else y[:, 0].copy()


class Stream:
    """A retiming of input that comes in chunks: process(chunk) returns the
    output frames it completes, process(last_chunk, last=True) the rest.
    The concatenated outputs equal retime's on the whole input.

    Channel kinds, declared before the input comes (retime finds them in
    its input; these give the same bytes when they say the same):
    held={column: value}; unwrap=True or columns (degrees, wrapped back
    into [-180, 180]), {column: period} (into [-period/2, period/2]) or
    {column: (period, lo, hi)}; rotations and quaternions as retime's. The stream then
    works in float64 over the wide channels (4 a moving joint)."""

    def __init__(self, map: Map, channels: int = 1, kernel: Optional[str] = None,
                 dtype=np.float32, *, held=None, unwrap=None, rotations=None,
                 quaternions=None) -> None:
        self.dtype = np.dtype(dtype)
        if self.dtype not in _SAMPLE:
            raise ValueError("Stream dtype: float32 or float64")
        self._map = map
        self.channels = _whole(channels, "channels", 1, 1 << 30)
        self._plan = None
        self._s = None
        if held or (unwrap is not None and unwrap is not False) or rotations or quaternions:
            self._plan = _plan_declared(self.channels, held, unwrap, rotations, quaternions)
        self._wide = self._plan.wide() if self._plan else self.channels
        self._type = np.dtype(np.float64) if self._plan else self.dtype
        err = ctypes.c_int()
        self._s = _stream_new(map._m, self._wide, _kernel(kernel), _SAMPLE[self._type],
                              ctypes.byref(err))
        if not self._s:
            raise ValueError(f"stream: {_err(err.value)}")

    def __del__(self) -> None:
        s = getattr(self, "_s", None)
        if s:
            _stream_free(s)
            self._s = None

    def process(self, chunk: np.ndarray, last: bool = False) -> np.ndarray:
        """The output frames chunk completes (all of the rest with last)."""
        a = np.ascontiguousarray(chunk, dtype=self.dtype)
        n = a.shape[0] if a.ndim else 0
        if a.ndim == 2 and a.shape[1] != self.channels or a.ndim > 2 or \
           (a.ndim == 1 and self.channels != 1 and n):
            raise ValueError(f"chunk of shape {a.shape} for {self.channels} channels")
        if self._plan is None:
            y = self._run(a, n, last)
        else:
            # the command line's pump: in (unwrap), expand, the stream over
            # the wide channels, reduce, out (wrap, held)
            d = np.array(a.reshape(n, self.channels), dtype=np.float64)
            _ch_in(self._plan._p, d.ctypes.data, n, 1)
            wide = np.empty((n, self._wide), dtype=np.float64)
            _ch_expand(self._plan._p, d.ctypes.data_as(_c_double_p),
                       wide.ctypes.data_as(_c_double_p), n)
            yw = self._run(wide, n, last)
            M = yw.shape[0]
            y = np.empty((M, self.channels), dtype=np.float64)
            _ch_reduce(self._plan._p, yw.ctypes.data, y.ctypes.data, M, 1)
            _ch_out(self._plan._p, y.ctypes.data, M, 1)
            y = y.astype(self.dtype, copy=False)
        return y[:, 0].copy() if a.ndim == 1 else y

    def _run(self, a: np.ndarray, n: int, last: bool) -> np.ndarray:
        """n frames of a (the stream's own channels and type) through the
        library's stream: every output frame they complete."""
        pieces = []
        pos = 0
        cap = 8192
        fn = _stream_process[self._type]
        size = self._type.itemsize * self._wide
        while True:
            out = np.empty((cap, self._wide), dtype=self._type)
            used = ctypes.c_size_t()
            made = ctypes.c_size_t()
            rc = fn(self._s, a.ctypes.data + pos * size if n else None, n - pos,
                    ctypes.byref(used), out.ctypes.data, cap, ctypes.byref(made), int(last))
            if rc < 0:
                raise ValueError(f"stream: {_err(rc)}")
            pos += used.value
            pieces.append(out[:made.value])
            if rc == 1 or (pos >= n and made.value < cap):
                break
        return np.concatenate(pieces) if pieces else np.empty((0, self._wide), self._type)


# ---- BVH clips ---------------------------------------------------------------

_bvh_new = _fn("rp_bvh_new", _vp)
_bvh_free = _fn("rp_bvh_free", None, _vp)
_bvh_open = _fn("rp_bvh_open", ctypes.c_int, _vp, ctypes.c_char_p, ctypes.c_char_p)
_bvh_error = _fn("rp_bvh_error", ctypes.c_char_p, _vp)
_bvh_channels = _fn("rp_bvh_channels", ctypes.c_int, _vp)
_bvh_frames = _fn("rp_bvh_frames", ctypes.c_longlong, _vp)
_bvh_rate = _fn("rp_bvh_rate", ctypes.c_double, _vp)
_bvh_name = _fn("rp_bvh_channel_name", ctypes.c_char_p, _vp, ctypes.c_int)
_bvh_axis = _fn("rp_bvh_channel_axis", ctypes.c_int, _vp, ctypes.c_int)
_bvh_joints = _fn("rp_bvh_joints", ctypes.c_int, _vp, ctypes.POINTER(_c_int_p),
                  ctypes.POINTER(ctypes.c_char_p))
_bvh_read = _fn("rp_bvh_read", ctypes.c_long, _vp, _c_double_p, ctypes.c_long)
_bvh_save = _fn("rp_bvh_save", ctypes.c_int, _vp, ctypes.c_char_p, _c_double_p,
                ctypes.c_longlong, ctypes.c_double)


class Clip:
    """A BVH clip read through the library (rp_bvh: the command line's
    reader): frames (frames, channels) float64, rate (Hz), names
    ("Hips.Xrotation"), angles (the rotation columns), joints ((i, j, k,
    "ZXY") for each joint of three rotation columns). It keeps what the
    file looks like, so that write() gives the file's own hierarchy,
    number formats and layout; write(path) of the frames as read is the
    file byte for byte where the command line's -v 1 is."""

    def __init__(self, path) -> None:
        self._c = _bvh_new()
        if not self._c:
            raise MemoryError("BVH clip")
        name = os.fsencode(path)
        rc = _bvh_open(self._c, name, name)
        if rc != 0:
            msg = _bvh_error(self._c).decode(errors="replace")
            _bvh_free(self._c)
            self._c = None
            raise (OSError if rc == -5 else ValueError)(msg)
        ch, n = _bvh_channels(self._c), _bvh_frames(self._c)
        self.rate = _bvh_rate(self._c)
        self.names = [_bvh_name(self._c, c).decode(errors="replace") for c in range(ch)]
        self.angles = [c for c in range(ch) if _bvh_axis(self._c, c) > 0]
        idx, axes = _c_int_p(), ctypes.c_char_p()
        j = _bvh_joints(self._c, ctypes.byref(idx), ctypes.byref(axes))
        ax = ctypes.string_at(axes, 3 * j).decode() if j > 0 else ""
        self.joints = [(idx[3 * k], idx[3 * k + 1], idx[3 * k + 2], ax[3 * k:3 * k + 3])
                       for k in range(j)]
        self.frames = np.empty((n, ch), dtype=np.float64)
        got = _bvh_read(self._c, self.frames.ctypes.data_as(_c_double_p), n)
        if got != n:
            raise ValueError(_bvh_error(self._c).decode(errors="replace") or
                             f"{path}: {got} of {n} frames read")

    def __del__(self) -> None:
        if getattr(self, "_c", None):
            _bvh_free(self._c)
            self._c = None

    def retime(self, velocity: Velocity, *, mode: str = "source", kernel: Optional[str] = None,
               curve: str = "linear", keep_ends: Optional[bool] = None,
               out_rate: Optional[float] = None, antialias: bool = True,
               rotations: bool = True, **kw) -> np.ndarray:
        """The clip's frames retimed as the command line retimes a BVH file
        (its bytes, written by write()): channels constant over the clip
        held, rotations unwrapped, each joint's three angles as one
        rotation (rotations=False: each angle alone, as --rotations euler),
        cubic unless kernel says. The ends are kept by default, as the
        command line keeps them: in source and paper mode, unless a length
        or duration is given or a constant speed changes the rate (which
        keeps its exact step); keep_ends says otherwise."""
        if keep_ends is None:
            exact_step = out_rate is not None and isinstance(velocity, (int, float, np.number))
            keep_ends = mode in ("source", "paper") and not exact_step and \
                kw.get("length") is None and kw.get("duration") is None
        return retime(self.frames, self.rate, velocity, mode=mode, kernel=kernel, curve=curve,
                      keep_ends=keep_ends, out_rate=out_rate, antialias=antialias, held=True,
                      unwrap=self.angles, rotations=self.joints if rotations else None, **kw)

    def write(self, path, frames: Optional[np.ndarray] = None,
              out_rate: Optional[float] = None) -> None:
        """frames (default: the clip's own) as a BVH file at path, in the
        clip's hierarchy and formats; out_rate: the Frame Time of that rate
        (default: the clip's line as written). Through a temporary file
        renamed onto path when whole."""
        f = self.frames if frames is None else np.ascontiguousarray(frames, dtype=np.float64)
        if f.ndim != 2 or f.shape[1] != self.frames.shape[1]:
            raise ValueError(f"frames of shape {f.shape}: give (frames, {self.frames.shape[1]})")
        rate = 0.0 if out_rate is None else float(out_rate)
        if not (rate >= 0 and math.isfinite(rate)):
            raise ValueError(f"out_rate {out_rate!r}: give the rate in Hz")
        rc = _bvh_save(self._c, os.fsencode(path), f.ctypes.data_as(_c_double_p), f.shape[0],
                       rate)
        if rc != 0:
            raise OSError(_bvh_error(self._c).decode(errors="replace"))


def read_bvh(path) -> Clip:
    """A BVH file read through the library: a Clip (frames, rate, names,
    angles, joints; retime(), write()). A file that is not one raises
    ValueError with FILE:LINE and what is wrong."""
    return Clip(path)
