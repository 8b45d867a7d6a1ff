"""The work of the add-on over Blender's data, apart from its interface.

bake():  every channel of an action sampled at its whole frames, retimed
         through the library (reparam.retime), one key an output frame.
move_keys(): the keys themselves moved through the map: each key's time
         to its output time (tau), its handles' time offsets scaled by the
         local speed there, values kept.
Both write a new action; the original is left as it was.

Rotations, as the command line takes them (doc/guide.md of the
repository, "Angles and held channels" and "Quaternion rotations"), by
the library's channel kinds (reparam.retime's unwrap=, rotations= and
quaternions=: no rotation math of the add-on's own): Euler channels are
unwrapped (no 2 pi jump for the kernel to smear) and stay unwrapped (an
F-curve goes on turning); quaternion channels are read on one hemisphere
frame to frame, retimed, and written unit; with rotations="QUATERNION"
an Euler triple goes through quaternions and back, each frame's angles
the branch nearest the angles blended on their own.
"""
from __future__ import annotations

import numpy as np


def reparam_module():
    """The reparam module: the copy in the add-on's zip (make
    blender-addon puts the module and libreparam.so there), else one
    installed for Blender's Python (pip install of the repository)."""
    try:
        from . import reparam  # type: ignore
        return reparam
    except ImportError:
        pass
    try:
        import reparam  # type: ignore
        return reparam
    except ImportError as e:
        raise RuntimeError(
            "the reparam Python module is not found: install the add-on zip that "
            "'make blender-addon' builds (it carries the module), or pip install the "
            "repository for the Python that Blender runs") from e


def _owner(obj, data_path):
    """The struct a channel animates (the object, or a pose bone)."""
    head = data_path.rsplit(".", 1)[0] if "." in data_path else ""
    if not head:
        return obj
    try:
        return obj.path_resolve(head)
    except ValueError:
        return None


SPEED_PROP = "reparam_speed"   # the drawn speed: a property the animator keys
WARP_PROP = "reparam_warp"     # the drawn warp: source frame over output frame
TIMING = ('["%s"]' % SPEED_PROP, '["%s"]' % WARP_PROP)


def _groups(action, keep=None):
    """The action's F-curves as channels: (data_path, [fcurves by index]);
    the timing curves left out, and with keep (a data_path test) only the
    channels it takes."""
    by_path = {}
    for fc in action.fcurves:
        if fc.data_path in TIMING or (keep and not keep(fc.data_path)):
            continue
        by_path.setdefault(fc.data_path, []).append(fc)
    return [(p, sorted(fcs, key=lambda f: f.array_index)) for p, fcs in by_path.items()]


def timing_curve(action, prop):
    """The action's F-curve of the drawn timing property, or None."""
    return action.fcurves.find('["%s"]' % prop)


def drawn_speed(action, rate):
    """The speed the animator drew (SPEED_PROP's curve, through Blender's
    own evaluation), as a velocity over the action's time: one breakpoint a
    source frame, (seconds, speeds)."""
    fc = timing_curve(action, SPEED_PROP)
    if fc is None:
        raise ValueError(f"{action.name}: no '{SPEED_PROP}' curve to read the speed from "
                         "(Key > Add Speed Curve (reparam) makes one)")
    f0, f1 = (int(round(v)) for v in action.frame_range)
    frames = np.arange(f0, f1 + 1, dtype=np.float64)
    return ((frames - f0) / rate, np.array([fc.evaluate(f) for f in frames]))


def drawn_warp(action, rate):
    """The warp the animator drew (WARP_PROP's curve: the source frame
    shown at each output frame, as Maya's timeWarp), as warp keys: one a
    whole output frame over the curve's keyed span, (output seconds, source
    seconds), both from the action's first frame."""
    fc = timing_curve(action, WARP_PROP)
    if fc is None or len(fc.keyframe_points) < 2:
        raise ValueError(f"{action.name}: no '{WARP_PROP}' curve of two keys or more "
                         "(Key > Add Warp Curve (reparam) makes one)")
    f0 = int(round(action.frame_range[0]))
    k0, k1 = fc.keyframe_points[0].co[0], fc.keyframe_points[-1].co[0]
    out = np.arange(int(np.ceil(k0)), int(np.floor(k1)) + 1, dtype=np.float64)
    src = np.array([fc.evaluate(f) for f in out])
    return ((out - out[0]) / rate, (src - f0) / rate)


def copy_curves(action, new, keep):
    """The channels a selection leaves out, copied into new as they are."""
    for fc in action.fcurves:
        if fc.data_path in TIMING or keep(fc.data_path):
            continue
        nf = new.fcurves.new(fc.data_path, index=fc.array_index,
                             action_group=fc.group.name if fc.group else "")
        nf.keyframe_points.add(len(fc.keyframe_points))
        for kp, nk in zip(fc.keyframe_points, nf.keyframe_points):
            nk.co = kp.co
            nk.interpolation = kp.interpolation
            nk.handle_left_type, nk.handle_right_type = kp.handle_left_type, kp.handle_right_type
            nk.handle_left, nk.handle_right = kp.handle_left, kp.handle_right
        nf.update()


OPEN = (-np.inf, np.inf)   # an angle's range left open: outputs stay unwrapped
EULER_ORDERS = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")


def _euler_joint(at, order):
    """The library's joint for Blender's Euler `order` at columns at..at+2
    (x, y, z): Blender's "XYZ" applies X first, R = Rz Ry Rx, and the
    library takes the axes in the order of that product."""
    axes = order[::-1]
    return tuple(at + "XYZ".index(a) for a in axes) + (axes,)


def _markers(action, new, m, f0, rate):
    """The source action's pose markers on the new action, each at the
    output frame its source frame maps to (source and paper mode: tau)."""
    for mk in action.pose_markers:
        t = float(m.tau((mk.frame - f0) / rate))
        nm = new.pose_markers.new(mk.name)
        nm.frame = int(round(f0 + t * rate))


def bake(obj, action, velocity, *, rate, mode="source", kernel="cubic", curve="linear",
         keep_ends=False, rotations="EULER", name=None, antialias=True,
         interpolation="LINEAR", keep=None):
    """The retimed copy of `action` (of object `obj`), baked: a key at every
    output frame, of `interpolation` (LINEAR, BEZIER, CONSTANT, or SOURCE:
    each curve's source's first key's); its pose markers retimed (source
    mode). Returns the new action."""
    import bpy

    rp = reparam_module()
    f0, f1 = (int(round(v)) for v in action.frame_range)
    frames = np.arange(f0, f1 + 1, dtype=np.float64)
    cols, plan = [], []   # plan: (data_path, fcurves, kind, first column, width)
    unwrap, joints, quats = {}, [], []   # the channel kinds, for the library
    for path, fcs in _groups(action, keep):
        owner = _owner(obj, path)
        order = getattr(owner, "rotation_mode", "XYZ") if owner is not None else "XYZ"
        vals = np.array([[fc.evaluate(f) for f in frames] for fc in fcs]).T  # (n, c)
        at, kind = len(cols), "plain"
        if path.endswith("rotation_quaternion") and len(fcs) == 4:
            quats.append(tuple(range(at, at + 4)))
        elif path.endswith("rotation_euler") and len(fcs) == 3:
            if rotations == "QUATERNION" and order in EULER_ORDERS:
                # the library's Euler joints are in degrees
                kind = "degrees"
                vals = np.degrees(vals)
                joints.append(_euler_joint(at, order))
                unwrap.update({c: (360.0,) + OPEN for c in range(at, at + 3)})
            else:
                unwrap.update({c: (2 * np.pi,) + OPEN for c in range(at, at + 3)})
        plan.append((path, fcs, kind, at, vals.shape[1]))
        cols.extend(vals.T)
    if not cols:
        raise ValueError(f"{action.name}: no channels to retime")
    x = np.ascontiguousarray(np.array(cols).T)          # (n, channels)
    y = rp.retime(x, rate, velocity, mode=mode, kernel=kernel, curve=curve,
                  keep_ends=keep_ends, antialias=antialias, unwrap=unwrap or None,
                  rotations=joints or None, quaternions=quats or None)
    m = y.shape[0]
    new = bpy.data.actions.new(name or f"{action.name}.retimed")
    out_frames = np.arange(f0, f0 + m, dtype=np.float64)
    for path, fcs, kind, at, width in plan:
        v = y[:, at:at + width]
        if kind == "degrees":
            v = np.radians(v)
        for j, fc in enumerate(fcs):
            nf = new.fcurves.new(fc.data_path, index=fc.array_index,
                                 action_group=fc.group.name if fc.group else "")
            nf.keyframe_points.add(m)
            co = np.empty(2 * m)
            co[0::2] = out_frames
            co[1::2] = v[:, j]
            nf.keyframe_points.foreach_set("co", co)
            how = interpolation
            if how == "SOURCE":
                how = fc.keyframe_points[0].interpolation if len(fc.keyframe_points) else \
                    "LINEAR"
            for kp in nf.keyframe_points:
                kp.interpolation = how
            nf.update()
    if keep:
        copy_curves(action, new, keep)
    if mode == "source" and action.pose_markers:
        _markers(action, new, rp.Map(rate, velocity, len(frames), mode="source", curve=curve,
                                     keep_ends=keep_ends), f0, rate)
    return new


PREVIEW_TRACK = "reparam preview"


def preview_of(obj):
    """obj's preview track (a soloed NLA track of one strip), or None."""
    ad = obj.animation_data
    if ad is None:
        return None
    return next((t for t in ad.nla_tracks if t.name == PREVIEW_TRACK), None)


def show_preview(obj, new):
    """new shown on obj without replacing its action: one strip on a soloed
    NLA track (a soloed track is evaluated alone, the active action
    ignored), replacing an earlier preview."""
    end_preview(obj, apply=False)
    ad = obj.animation_data
    track = ad.nla_tracks.new()
    track.name = PREVIEW_TRACK
    track.strips.new(new.name, int(round(new.frame_range[0])), new)
    track.is_solo = True


def end_preview(obj, *, apply):
    """End obj's preview: apply (its action becomes obj's active action,
    the one before kept with a fake user) or discard it (the action
    removed). False when obj had none."""
    track = preview_of(obj)
    if track is None:
        return False
    import bpy
    ad = obj.animation_data
    shown = track.strips[0].action if len(track.strips) else None
    ad.nla_tracks.remove(track)
    if shown is None:
        return True
    if apply:
        if ad.action is not None:
            ad.action.use_fake_user = True
        ad.action = shown
    elif shown.users == 0:
        bpy.data.actions.remove(shown)
    return True


def move_keys(obj, action, velocity, *, rate, curve="linear", keep_ends=False, name=None):
    """The retimed copy of `action` with its own keys moved through the map:
    for sparse keyframed animation. Source mode only (an output-mode curve
    may pass a time twice: bake that)."""
    import bpy

    rp = reparam_module()
    f0, f1 = (int(round(v)) for v in action.frame_range)
    n = f1 - f0 + 1
    m = rp.Map(rate, velocity, n, mode="source", curve=curve, keep_ends=keep_ends)
    eps = 1e-4  # seconds: the local speed as tau's slope
    new = bpy.data.actions.new(name or f"{action.name}.retimed")

    def out_frame(x):
        return f0 + float(m.tau((x - f0) / rate)) * rate

    def slope(x):
        t = (x - f0) / rate
        return float(m.tau(t + eps) - m.tau(t - eps)) / (2 * eps)

    for fc in action.fcurves:
        if fc.data_path in TIMING:
            continue
        nf = new.fcurves.new(fc.data_path, index=fc.array_index,
                             action_group=fc.group.name if fc.group else "")
        nf.keyframe_points.add(len(fc.keyframe_points))
        for kp, nk in zip(fc.keyframe_points, nf.keyframe_points):
            x, val = kp.co
            g = slope(x)
            nx = out_frame(x)
            nk.co = (nx, val)
            nk.interpolation = kp.interpolation
            # handles the user set are scaled by the local speed; automatic
            # ones Blender computes again from the moved keys
            nk.handle_left_type = kp.handle_left_type
            nk.handle_right_type = kp.handle_right_type
            if kp.handle_left_type in ("FREE", "ALIGNED"):
                nk.handle_left = (nx + (kp.handle_left[0] - x) * g, kp.handle_left[1])
            if kp.handle_right_type in ("FREE", "ALIGNED"):
                nk.handle_right = (nx + (kp.handle_right[0] - x) * g, kp.handle_right[1])
        nf.update()
    _markers(action, new, m, f0, rate)
    return new
