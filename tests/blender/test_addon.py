"""tests/blender/test_addon.py - the Blender add-on, headless (make check-blender).

    blender -b --factory-startup --python-exit-code 1 \\
        --python tests/blender/test_addon.py -- ADDON.zip CLIP.bvh VELOCITY.vel

Installs the add-on from its zip (into BLENDER_USER_SCRIPTS, a temporary
directory make gives), builds actions from a real BVH clip by script
(Blender 3.4's own BVH importer fails on Python 3.11: open(..., 'rU')),
runs the operator, and checks the new actions' keys against the
library's retime of the same channels, computed here:

  - bake, Euler: every key at its output frame equals reparam.retime of the
    unwrapped channels (float32 keys: within 2e-5 relative), the key count
    is the map's output length, the original action is kept;
  - bake, quaternions: unit quaternions equal to the retimed, normalized,
    hemisphere-aligned channels (the test's own model of the library's
    quaternion channels, which the add-on now uses); Euler through
    quaternions: the same rotations as the retimed quaternions;
  - move keys: sparse keys land on tau of their times, free handles scaled
    by the local speed, values kept;
  - errors: a bad velocity file reports FILE:LINE; moving keys in output
    mode is refused.
"""
import math
import sys

import bpy
import numpy as np
from mathutils import Euler, Quaternion

args = sys.argv[sys.argv.index("--") + 1:]
ZIP, CLIP, VEL = args[0], args[1], args[2]
fails, passes = [], 0


def check(cond, what):
    global passes
    if cond:
        passes += 1
    else:
        fails.append(what)
        print("FAIL:", what)


bpy.ops.preferences.addon_install(filepath=ZIP, overwrite=True)
bpy.ops.preferences.addon_enable(module="reparam_retime")
from reparam_retime import retime as addon  # noqa: E402

rp = addon.reparam_module()
print("blender: reparam module from", rp.__file__)
import reparam_retime  # noqa: E402

check([item[0] for item in reparam_retime.KERNELS] == [name for name, _ in rp.kernels()],
      "the kernel menu is the library's list")


def read_bvh(path):
    """The first joint's channel names and the MOTION rows (frames, cols)."""
    with open(path) as f:
        text = f.read()
    head, motion = text.split("MOTION", 1)
    names = next(line.split()[2:] for line in head.splitlines() if "CHANNELS" in line)
    lines = motion.strip().splitlines()
    frame_time = float(lines[1].split(":")[1])
    rows = np.array([[float(v) for v in line.split()] for line in lines[2:] if line.strip()])
    return names, rows, frame_time


names, rows, frame_time = read_bvh(CLIP)
n = rows.shape[0]
scene = bpy.context.scene
scene.render.fps, scene.render.fps_base = round(1 / frame_time), 1.0
rate = scene.render.fps
# the rotation column (beyond the root's six) with the largest jump: an
# Euler flip, where unwrapping matters
rot = rows[:, 6:]
flip = 6 + int(np.argmax(np.abs(np.diff(rot, axis=0)).max(axis=0)))
flip_triple = 6 + 3 * ((flip - 6) // 3)
print(f"blender: {n} frames at {rate} Hz; columns {flip_triple}..{flip_triple + 2} "
      f"(largest jump {np.abs(np.diff(rows[:, flip])).max():.1f} degrees)")


def make_object(name, rotation_mode):
    obj = bpy.data.objects.new(name, None)
    scene.collection.objects.link(obj)
    obj.rotation_mode = rotation_mode
    obj.animation_data_create()
    act = bpy.data.actions.new(name + "Action")
    obj.animation_data.action = act
    return obj, act


def fill(act, path, values):
    """values (frames, c) as keys at frames 1 .. n, LINEAR."""
    for j in range(values.shape[1]):
        fc = act.fcurves.new(path, index=j, action_group="Hips")
        fc.keyframe_points.add(values.shape[0])
        co = np.empty(2 * values.shape[0])
        co[0::2] = np.arange(1, values.shape[0] + 1)
        co[1::2] = values[:, j]
        fc.keyframe_points.foreach_set("co", co)
        for kp in fc.keyframe_points:
            kp.interpolation = "LINEAR"
        fc.update()


def keys(act, path, width):
    """The action's keys of path: frames (m,), values (m, width)."""
    fcs = sorted([fc for fc in act.fcurves if fc.data_path == path], key=lambda f: f.array_index)
    co = []
    for fc in fcs:
        c = np.empty(2 * len(fc.keyframe_points))
        fc.keyframe_points.foreach_get("co", c)
        co.append(c)
    return co[0][0::2], np.array([c[1::2] for c in co]).T


def run_op(obj, **kw):
    bpy.context.view_layer.objects.active = obj
    return bpy.ops.anim.reparam_retime(**kw)


# ---- bake, Euler --------------------------------------------------------------
euler_cols = np.radians(rows[:, flip_triple:flip_triple + 3])
loc = rows[:, 0:3]
obj, act = make_object("Walker", "ZXY")
fill(act, "location", loc)
fill(act, "rotation_euler", euler_cols)
res = run_op(obj, velocity_kind="FILE", velocity_file=VEL, kernel="cubic", rotations="EULER")
check(res == {"FINISHED"}, f"bake: {res}")
new = obj.animation_data.action
check(new is not act and new.name == "WalkerAction.retimed", f"the new action: {new.name}")
check(act.name in bpy.data.actions and act.use_fake_user, "the original action is kept")
# the operator keeps the ends by default, as the command line does for BVH
want = rp.retime(np.ascontiguousarray(np.hstack([loc, np.unwrap(euler_cols, axis=0)])), rate,
                 VEL, kernel="cubic", keep_ends=True)
M = rp.Map(rate, VEL, n, keep_ends=True).output_length()
fr, lv = keys(new, "location", 3)
_, ev = keys(new, "rotation_euler", 3)
check(len(fr) == M and want.shape[0] == M, f"bake: {len(fr)} keys, the map says {M}")
check(fr[0] == 1 and fr[-1] == M, f"bake: keys from frame {fr[0]} to {fr[-1]}")
got = np.hstack([lv, ev])
check(np.abs(lv[-1] - loc[-1]).max() < 1e-5 and np.abs(lv[0] - loc[0]).max() < 1e-5,
      f"bake: the first and last keys are not the first and last poses: {lv[-1]} vs {loc[-1]}")
err = np.abs(got - want).max() / max(1.0, np.abs(want).max())
check(err < 2e-5, f"bake: keys vs reparam.retime: {err:.3g}")
for k in (0, 1, M // 3, M - 1):
    v = new.fcurves.find("location", index=1).evaluate(1 + k)
    check(abs(v - want[k, 1]) < 2e-5 * max(1, abs(want[k, 1])), f"bake: frame {k}: {v} vs {want[k, 1]}")
# unwrapped: no 2 pi jump (the 339-degree one) survives; an Euler flip (a
# jump below pi, the same rotation written otherwise) is the quaternion
# mode's to remove
jump, wrapped = np.abs(np.diff(ev, axis=0)).max(), np.abs(np.diff(euler_cols, axis=0)).max()
check(jump < math.pi and wrapped > math.pi,
      f"bake: the rotation jumps {jump:.2f} rad between frames (the input {wrapped:.2f})")
print(f"blender: bake {M} frames, worst {err:.2g}")

# ---- bake, quaternions (and Euler through quaternions) ------------------------
order = "ZXY"
quats = np.array([list(Euler(e, order).to_quaternion()) for e in euler_cols])
qobj, qact = make_object("QWalker", "QUATERNION")
fill(qact, "rotation_quaternion", quats)
res = run_op(qobj, velocity_kind="CONSTANT", velocity=0.5, kernel="cubic")
check(res == {"FINISHED"}, f"bake quaternions: {res}")
_, qv = keys(qobj.animation_data.action, "rotation_quaternion", 4)


def quaternion_model(q, v):
    """The test's own model of quaternion channels at speed v: each frame
    on the side of the one before, retimed, normalized."""
    aligned = q.copy()
    for i in range(1, len(aligned)):
        if np.dot(aligned[i], aligned[i - 1]) < 0:
            aligned[i] = -aligned[i]
    w = rp.retime(np.ascontiguousarray(aligned), rate, v, kernel="cubic", keep_ends=True)
    return w / np.linalg.norm(w, axis=1, keepdims=True)


wq = quaternion_model(quats, 0.5)
check(np.abs(np.linalg.norm(qv, axis=1) - 1).max() < 1e-5, "quaternion keys are unit")
check(np.abs(qv - wq).max() < 2e-5, f"quaternion keys vs retime: {np.abs(qv - wq).max():.3g}")
eobj, eact = make_object("EQWalker", order)
fill(eact, "rotation_euler", euler_cols)
res = run_op(eobj, velocity_kind="CONSTANT", velocity=0.5, kernel="cubic", rotations="QUATERNION")
check(res == {"FINISHED"}, f"bake Euler through quaternions: {res}")
_, eqv = keys(eobj.animation_data.action, "rotation_euler", 3)
worst = 0.0
for i in range(0, len(eqv), 7):
    q = Euler(eqv[i], order).to_quaternion()
    worst = max(worst, 1 - abs(q.dot(Quaternion(wq[i]))))
check(len(eqv) == len(wq) and worst < 1e-6, f"Euler through quaternions: {worst:.3g}")
dobj, dact = make_object("DWalker", order)
fill(dact, "rotation_euler", euler_cols)
run_op(dobj, velocity_kind="CONSTANT", velocity=0.5, kernel="cubic")
_, dv = keys(dobj.animation_data.action, "rotation_euler", 3)
check(np.array_equal(dv, eqv), "the default rotations are not quaternions (as for BVH)")

# ---- move sparse keys ---------------------------------------------------------
sobj, sact = make_object("Bounce", "XYZ")
fc = sact.fcurves.new("location", index=2)
for x, y in ((1, 0.0), (25, 3.0), (60, 0.0), (100, 2.0)):
    kp = fc.keyframe_points.insert(x, y)
    kp.handle_left_type = kp.handle_right_type = "FREE"
    kp.handle_left = (x - 5, y + 0.5)
    kp.handle_right = (x + 4, y - 0.5)
fc.update()
res = run_op(sobj, velocity_kind="CONSTANT", velocity=0.5, method="MOVE")
check(res == {"FINISHED"}, f"move keys: {res}")
nf = sobj.animation_data.action.fcurves.find("location", index=2)
m = rp.Map(rate, 0.5, 100)
for kp, (x, y) in zip(nf.keyframe_points, ((1, 0.0), (25, 3.0), (60, 0.0), (100, 2.0))):
    want_x = 1 + float(m.tau((x - 1) / rate)) * rate
    check(abs(kp.co[0] - want_x) < 1e-3 and kp.co[1] == y, f"move: key {x} -> {tuple(kp.co)}, want {want_x}")
    check(abs((kp.handle_left[0] - kp.co[0]) - (-10)) < 1e-3 and
          abs((kp.handle_right[0] - kp.co[0]) - 8) < 1e-3, f"move: handles of key {x} not scaled by 2")

# ---- output mode with the defaults, markers, scene range, exact poses ---------
oobj, oact = make_object("OWalker", "XYZ")
fill(oact, "location", loc)
OUT = "0 1\n0.5 1\n0.5 0\n0.8 0\n0.8 -1\n1.2 -1\n"   # play, hold, back
ovel = bpy.app.tempdir + "out.vel"
with open(ovel, "w") as f:
    f.write(OUT)
res = run_op(oobj, velocity_kind="FILE", velocity_file=ovel, mode="output", kernel="linear")
check(res == {"FINISHED"}, f"output mode with the defaults (Keep ends on), a hold and a "
                           f"reverse: {res}")
_, ov = keys(oobj.animation_data.action, "location", 3)
wo = rp.retime(np.ascontiguousarray(loc), rate, ovel, mode="output", kernel="linear")
check(ov.shape == wo.shape and np.abs(ov - wo).max() < 2e-5,
      f"output mode vs reparam.retime: {ov.shape} {wo.shape}")
scene = bpy.context.scene
new_range = tuple(int(round(f)) for f in oobj.animation_data.action.frame_range)
check((scene.frame_start, scene.frame_end) == new_range,
      f"the scene range {scene.frame_start}-{scene.frame_end}, the action's {new_range}")
# pose markers go through the same map
mobj, mact = make_object("MWalker", "XYZ")
fill(mact, "location", loc)
for name, fr_ in (("start", 1), ("step", 41), ("stop", 101)):
    mk = mact.pose_markers.new(name)
    mk.frame = fr_
run_op(mobj, velocity_kind="CONSTANT", velocity=0.5, kernel="cubic")
mm = rp.Map(rate, 0.5, n, keep_ends=True)
got_m = {mk.name: mk.frame for mk in mobj.animation_data.action.pose_markers}
for name, fr_ in (("start", 1), ("step", 41), ("stop", 101)):
    want_f = int(round(1 + float(mm.tau((fr_ - 1) / rate)) * rate))
    check(got_m.get(name) == want_f, f"marker {name}: frame {got_m.get(name)}, want {want_f}")
# no anti-aliasing: at v = 2 the keys are every 2nd captured pose, as keyed
aobj, aact = make_object("AWalker", "XYZ")
fill(aact, "location", loc)
run_op(aobj, velocity_kind="CONSTANT", velocity=2.0, kernel="linear", antialias=False,
       keep_ends=False, interpolation="CONSTANT")
_, av = keys(aobj.animation_data.action, "location", 3)
_, src = keys(aact, "location", 3)
check(np.array_equal(av, src[::2][:len(av)]) and len(av) == (n + 1) // 2,
      f"no anti-aliasing at v = 2: not every 2nd pose ({len(av)} keys)")
check(all(kp.interpolation == "CONSTANT" for fc in aobj.animation_data.action.fcurves
          for kp in fc.keyframe_points), "the interpolation asked is not the keys'")

# ---- timing drawn in the Graph Editor: a speed curve, a warp curve -----------
for o in bpy.context.selected_objects:
    o.select_set(False)
cobj, cact = make_object("CWalker", "XYZ")
fill(cact, "location", loc)
bpy.context.view_layer.objects.active = cobj
res = bpy.ops.anim.reparam_add_timing(kind="SPEED")
check(res == {"FINISHED"}, f"add a speed curve: {res}")
sfc = cact.fcurves.find('["reparam_speed"]')
check(sfc is not None and len(sfc.keyframe_points) == 2, "the speed curve is not keyed")
# the animator draws: 1 at the start, 0.5 at the end
sfc.keyframe_points[-1].co[1] = 0.5
sfc.update()
res = run_op(cobj, velocity_kind="CURVE", kernel="cubic", keep_ends=False)
check(res == {"FINISHED"}, f"bake by the drawn speed: {res}")
f0 = int(round(cact.frame_range[0]))
fr_all = np.arange(f0, int(round(cact.frame_range[1])) + 1, dtype=np.float64)
drawn = ((fr_all - f0) / rate, np.array([sfc.evaluate(f) for f in fr_all]))
wc = rp.retime(np.ascontiguousarray(loc), rate, drawn, kernel="cubic")
_, cv = keys(cobj.animation_data.action, "location", 3)
check(cv.shape == wc.shape and np.abs(cv - wc).max() < 2e-5,
      f"drawn speed vs reparam.retime: {cv.shape} {wc.shape}")
check(cobj.animation_data.action.fcurves.find('["reparam_speed"]') is None,
      "the speed curve was retimed as a channel")
# a warp: source frame over output frame, the identity at first, then drawn
# to reach the action's middle at its end (half speed)
wobj, wact = make_object("WWalker", "XYZ")
fill(wact, "location", loc)
bpy.context.view_layer.objects.active = wobj
bpy.ops.anim.reparam_add_timing(kind="WARP")
wfc = wact.fcurves.find('["reparam_warp"]')
wfc.keyframe_points[-1].co[1] = 1 + (n - 1) / 2
wfc.update()
res = run_op(wobj, velocity_kind="WARP", kernel="cubic")
check(res == {"FINISHED"}, f"bake by the drawn warp: {res}")
out_f = np.arange(1, n + 1, dtype=np.float64)
wkeys = ((out_f - 1) / rate, (np.array([wfc.evaluate(f) for f in out_f]) - 1) / rate)
ww = rp.retime(np.ascontiguousarray(loc), rate, wkeys, mode="warp", kernel="cubic")
_, wv = keys(wobj.animation_data.action, "location", 3)
check(wv.shape == ww.shape and np.abs(wv - ww).max() < 2e-5 and len(wv) == n,
      f"drawn warp vs reparam.retime: {wv.shape} {ww.shape}")
check(abs(wv[-1, 0] - loc[(n - 1) // 2, 0]) < 0.5 * np.abs(np.diff(loc[:, 0])).max() + 1e-4,
      "the warp's last frame is not the action's middle")

# ---- a selection of curves, several objects at once ---------------------------
pobj, pact = make_object("PWalker", "XYZ")
fill(pact, "location", loc)
fill(pact, "scale", np.abs(loc) + 1)
for fc in pact.fcurves:
    fc.select = fc.data_path == "location"
qobj2, qact2 = make_object("P2Walker", "XYZ")
fill(qact2, "location", loc)
for o in bpy.context.selected_objects:
    o.select_set(False)
pobj.select_set(True)
qobj2.select_set(True)
res = run_op(pobj, velocity_kind="CONSTANT", velocity=0.5, kernel="cubic", channels="CURVES")
check(res == {"FINISHED"}, f"selected curves, two objects: {res}")
Mh = rp.Map(rate, 0.5, n, keep_ends=True).output_length()
fl, _ = keys(pobj.animation_data.action, "location", 3)
fs, sv = keys(pobj.animation_data.action, "scale", 3)
_, ss = keys(pact, "scale", 3)
check(len(fl) == Mh and np.array_equal(sv, ss) and len(fs) == n,
      f"selected curves: location {len(fl)} keys (want {Mh}), scale copied {len(fs)}")
check(qobj2.animation_data.action.name == "P2WalkerAction.retimed" and
      len(keys(qobj2.animation_data.action, "location", 3)[0]) == Mh,
      "the second selected object was not retimed")

# ---- selected bones of an armature ---------------------------------------------
arm = bpy.data.armatures.new("Rig")
aobj2 = bpy.data.objects.new("Rig", arm)
scene.collection.objects.link(aobj2)
for o in bpy.context.selected_objects:
    o.select_set(False)
aobj2.select_set(True)
bpy.context.view_layer.objects.active = aobj2
bpy.ops.object.mode_set(mode="EDIT")
for bname, y in (("Hip", 0.0), ("Knee", 1.0)):
    eb = arm.edit_bones.new(bname)
    eb.head, eb.tail = (0, y, 0), (0, y + 1, 0)
bpy.ops.object.mode_set(mode="POSE")
aobj2.animation_data_create()
ract = bpy.data.actions.new("RigAction")
aobj2.animation_data.action = ract
fill(ract, 'pose.bones["Hip"].location', loc)
fill(ract, 'pose.bones["Knee"].location', loc * 2)
arm.bones["Hip"].select = True
arm.bones["Knee"].select = False
bpy.ops.object.mode_set(mode="OBJECT")
res = run_op(aobj2, velocity_kind="CONSTANT", velocity=0.5, kernel="cubic", channels="BONES")
check(res == {"FINISHED"}, f"selected bones: {res}")
hf, _ = keys(aobj2.animation_data.action, 'pose.bones["Hip"].location', 3)
kf, kv = keys(aobj2.animation_data.action, 'pose.bones["Knee"].location', 3)
_, ksrc = keys(ract, 'pose.bones["Knee"].location', 3)
check(len(hf) == Mh and len(kf) == n and np.array_equal(kv, ksrc),
      f"selected bones: Hip {len(hf)} keys (want {Mh}), Knee copied {len(kf)}")

# ---- errors -------------------------------------------------------------------
bad = bpy.app.tempdir + "bad.vel"
with open(bad, "w") as f:
    f.write("0 1\n0.5 x\n")
try:
    run_op(obj, velocity_kind="FILE", velocity_file=bad)
    check(False, "a bad velocity file was taken")
except RuntimeError as e:
    check("bad.vel:2" in str(e), f"a bad velocity file: {e}")
try:
    run_op(sobj, velocity_kind="CONSTANT", velocity=0.5, method="MOVE", mode="output")
    check(False, "moving keys in output mode was taken")
except RuntimeError as e:
    check("moving keys needs the source mode" in str(e), f"move in output mode: {e}")

# ---- a preview: shown over the original, then discarded or applied -------------
vobj, vact = make_object("Preview", "XYZ")
fill(vact, "location", loc)
for o in bpy.context.selected_objects:
    o.select_set(False)
vobj.select_set(True)
res = run_op(vobj, velocity_kind="CONSTANT", velocity=0.5, kernel="cubic", preview=True)
check(res == {"FINISHED"}, f"preview: {res}")
track = addon.preview_of(vobj)
check(vobj.animation_data.action is vact and track is not None and track.is_solo,
      "preview: the original is not the active action under a soloed track")
shown = track.strips[0].action if track else None
want_p = rp.retime(np.ascontiguousarray(loc), rate, 0.5, kernel="cubic", keep_ends=True)
_, pv = keys(shown, "location", 3)
check(pv.shape == want_p.shape and np.abs(pv - want_p).max() < 2e-5,
      "preview: the strip's action is not the retime")
scene.frame_set(200)
check(abs(vobj.location[0] - want_p[199, 0]) < 2e-5 * max(1, abs(want_p[199, 0])),
      f"preview: frame 200 shows {vobj.location[0]}, the retime {want_p[199, 0]}")
shown_name = shown.name
bpy.ops.anim.reparam_preview_end(apply=False)
check(addon.preview_of(vobj) is None and vobj.animation_data.action is vact and
      shown_name not in bpy.data.actions, "discard: the preview is not gone")
scene.frame_set(200)
check(abs(vobj.location[0] - loc[199, 0]) < 1e-4, "discard: the original is not what shows")
run_op(vobj, velocity_kind="CONSTANT", velocity=0.5, kernel="cubic", preview=True)
bpy.ops.anim.reparam_preview_end(apply=True)
check(addon.preview_of(vobj) is None and vobj.animation_data.action is not vact and
      vact.use_fake_user and len(keys(vobj.animation_data.action, "location", 3)[0]) ==
      len(want_p), "apply: the previewed action is not the active one")

# ---- a round trip through Blender's own FBX and glTF exporters ---------------
# A clip the test builds (the capture's root position and the flipping
# joint), exported, imported, retimed with the defaults, exported,
# imported again: the twice-imported curves are reparam.retime of the
# once-imported ones (positions; rotations as rotations, against the test's
# own quaternion model), the length the map's.
import addon_utils  # noqa: E402

if not hasattr(np, "bool"):
    np.bool = bool   # Blender 3.4's glTF importer still names np.bool (numpy >= 1.24 removed it)
for mod in ("io_scene_fbx", "io_scene_gltf2"):
    addon_utils.enable(mod, default_set=True)


def only(o):
    for other in bpy.context.selected_objects:
        other.select_set(False)
    o.select_set(True)
    bpy.context.view_layer.objects.active = o


def export_import(o, path):
    """o written by Blender's exporter for path's format, deleted, read
    back: the imported object."""
    only(o)
    if path.endswith(".fbx"):
        bpy.ops.export_scene.fbx(filepath=path, use_selection=True, bake_anim=True,
                                 bake_anim_use_all_actions=False,
                                 bake_anim_use_nla_strips=False, bake_anim_simplify_factor=0)
    else:
        bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", use_selection=True,
                                  export_animations=True, export_nla_strips=False)
    bpy.data.objects.remove(o)
    before = set(bpy.data.objects)
    if path.endswith(".fbx"):
        bpy.ops.import_scene.fbx(filepath=path)
    else:
        bpy.ops.import_scene.gltf(filepath=path)
    (got,) = [x for x in bpy.data.objects if x not in before]
    return got


def sampled(o):
    """o's action at its whole frames: frames, location (m, 3), rotation
    as unit quaternions (m, 4), whatever the importer's rotation mode."""
    act = o.animation_data.action
    f0, f1 = (int(round(v)) for v in act.frame_range)
    fr = np.arange(f0, f1 + 1, dtype=np.float64)

    def curves(path, width):
        fcs = sorted([fc for fc in act.fcurves if fc.data_path == path],
                     key=lambda fc: fc.array_index)
        return np.array([[fc.evaluate(f) for f in fr] for fc in fcs]).T if len(fcs) == width \
            else None
    q = curves("rotation_quaternion", 4)
    if q is None:
        q = np.array([list(Euler(e, o.rotation_mode).to_quaternion())
                      for e in curves("rotation_euler", 3)])
    return fr, curves("location", 3), q / np.linalg.norm(q, axis=1, keepdims=True)


clip_n = 240
for ext in ("fbx", "glb"):
    cobj = bpy.data.objects.new("Clip", bpy.data.meshes.new("ClipMesh"))
    scene.collection.objects.link(cobj)
    cobj.rotation_mode = "XYZ"
    cobj.animation_data_create()
    cact = bpy.data.actions.new("ClipAction")
    cobj.animation_data.action = cact
    fill(cact, "location", loc[:clip_n] / 100)
    fill(cact, "rotation_euler", euler_cols[:clip_n])
    scene.frame_start, scene.frame_end = 1, clip_n
    path = bpy.app.tempdir + "clip." + ext
    imp = export_import(cobj, path)
    fr1, loc1, q1 = sampled(imp)
    res = run_op(imp, velocity_kind="CONSTANT", velocity=0.5, kernel="cubic")
    check(res == {"FINISHED"}, f"{ext}: the imported clip retimed: {res}")
    scene.frame_start, scene.frame_end = (int(round(v)) for v in
                                          imp.animation_data.action.frame_range)
    imp2 = export_import(imp, bpy.app.tempdir + "retimed." + ext)
    fr2, loc2, q2 = sampled(imp2)
    want_loc = rp.retime(np.ascontiguousarray(loc1), rate, 0.5, kernel="cubic", keep_ends=True)
    want_q = quaternion_model(q1, 0.5)
    M = rp.Map(rate, 0.5, len(fr1), keep_ends=True).output_length()
    check(len(fr2) == M == len(want_loc),
          f"{ext}: {len(fr2)} frames back, the map says {M} from {len(fr1)}")
    if len(fr2) == M:
        dl = np.abs(loc2 - want_loc).max() / max(1.0, np.abs(want_loc).max())
        dq = (1 - np.abs(np.sum(q2 * want_q, axis=1))).max()
        check(dl < 1e-5, f"{ext}: round-trip positions vs reparam.retime: {dl:.3g}")
        check(dq < 1e-6, f"{ext}: round-trip rotations vs the quaternion model: {dq:.3g}")
        print(f"blender: {ext} round trip {len(fr1)} -> {len(fr2)} frames, positions "
              f"{dl:.2g}, rotations {dq:.2g}")
    bpy.data.objects.remove(imp2)

print(f"blender: {passes} passed, {len(fails)} failed")
if fails:
    raise SystemExit(1)
