"""Retime an action by a velocity curve, through the reparam library.

Graph Editor and Dope Sheet: Key > Retime by Velocity (reparam). The
active object's action is retimed into a new action (NAME.retimed, made
active; the original is kept with a fake user; or, with Preview, shown
on a soloed NLA track over the original until applied or discarded):
baked, a key at every
output frame through the library's kernels (the default, for dense
motion capture), or its own keys moved through the time map (sparse
keyframed animation). The rules are the command line's: see the
repository's README ("In Blender") and doc/guide.md.
"""
bl_info = {
    "name": "reparam: retime by velocity",
    "author": "the reparam developers",
    "version": (0, 9, 0),
    "blender": (3, 4, 0),
    "location": "Graph Editor / Dope Sheet > Key > Retime by Velocity (reparam)",
    "description": "Slow motion and accelerated time for an action, by a velocity curve",
    "category": "Animation",
}

import os

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, StringProperty

from . import retime

def _kernel_items():
    """The menu of kernels: the library's own list (reparam.kernels()), in
    its order; without the module, cubic alone (the operator then says
    what is missing)."""
    try:
        return [(name, name, summary) for name, summary in retime.reparam_module().kernels()]
    except RuntimeError:
        return [("cubic", "cubic", "Keys' cubic")]


KERNELS = _kernel_items()


class ANIM_OT_reparam_retime(bpy.types.Operator):
    """Retime the active object's action by a velocity curve into a new action"""

    bl_idname = "anim.reparam_retime"
    bl_label = "Retime by Velocity (reparam)"
    bl_options = {"REGISTER", "UNDO"}

    velocity_kind: EnumProperty(
        name="Velocity", items=[("CONSTANT", "Constant", "one speed"),
                                ("FILE", "File", "a velocity file: TIME VELOCITY lines"),
                                ("CURVE", "Drawn speed", "the speed drawn as the action's "
                                 "'reparam_speed' curve in the Graph Editor (Key > Add Speed "
                                 "Curve)"),
                                ("WARP", "Drawn warp", "the source frame over the output "
                                 "frame, drawn as the 'reparam_warp' curve (Key > Add Warp "
                                 "Curve), as Maya's timeWarp")],
        default="CONSTANT")
    channels: EnumProperty(
        name="Channels", default="ALL",
        items=[("ALL", "All", "every channel of the action"),
               ("BONES", "Selected bones", "the selected pose bones' channels; the rest "
                "copied as it is"),
               ("CURVES", "Selected curves", "the F-curves selected in the Graph Editor; the "
                "rest copied as it is")])
    velocity: FloatProperty(name="Speed", default=0.5, min=-1e6, max=1e6,
                            description="below 1 slow motion, above 1 faster")
    velocity_file: StringProperty(name="Velocity file", subtype="FILE_PATH")
    mode: EnumProperty(
        name="Mode", default="source",
        items=[("source", "Source", "the curve over the action's own time"),
               ("output", "Output", "over the result's time: 0 holds, below 0 plays back")])
    method: EnumProperty(
        name="Keys", default="BAKE",
        items=[("BAKE", "Bake every frame", "a key at every output frame (dense mocap)"),
               ("MOVE", "Move the keys", "the action's own keys moved through the map")])
    kernel: EnumProperty(name="Kernel", items=KERNELS, default="cubic")
    rotations: EnumProperty(
        name="Rotations", default="QUATERNION",
        items=[("QUATERNION", "Quaternion", "Euler triples through quaternions and back (as "
                "reparam does for BVH: the short way where the angles flip)"),
               ("EULER", "Euler (unwrapped)", "each angle on its own, without 2 pi jumps")])
    keep_ends: BoolProperty(name="Keep ends", default=True,
                            description="the last output frame on the last pose (as reparam "
                                        "does for BVH); off: the speed alone gives the length. "
                                        "Source mode: an output-mode curve says itself where "
                                        "the result ends")
    antialias: BoolProperty(name="Anti-alias", default=True,
                            description="widen the kernel where time is compressed (off: an "
                                        "integral step reads the captured frames exactly, as "
                                        "reparam --no-antialias)")
    interpolation: EnumProperty(
        name="Interpolation", default="SOURCE",
        items=[("SOURCE", "As the source", "each new curve's keys as its source curve's "
                "first key"),
               ("LINEAR", "Linear", ""), ("BEZIER", "Bezier", ""), ("CONSTANT", "Constant", "")])
    scene_range: BoolProperty(name="Set the scene range", default=True,
                              description="the scene's start and end frames to the new "
                                          "action's")
    preview: BoolProperty(name="Preview", default=False,
                          description="show the result on a soloed NLA track "
                                      f"'{retime.PREVIEW_TRACK}' over the original, which "
                                      "stays the active action: Key > Apply or Discard "
                                      "Preview (reparam), or undo")

    @classmethod
    def poll(cls, context):
        obj = context.object
        return obj is not None and obj.animation_data is not None and \
            obj.animation_data.action is not None

    def _keep(self, obj, action):
        """The channels to retime (a data_path test), or None for all."""
        if self.channels == "BONES":
            if obj.type != "ARMATURE" or obj.pose is None:
                raise ValueError(f"{obj.name}: selected bones need an armature")
            names = {b.name for b in obj.pose.bones if b.bone.select}
            return lambda path: any(path.startswith('pose.bones["%s"]' % n) for n in names)
        if self.channels == "CURVES":
            paths = {fc.data_path for fc in action.fcurves if fc.select}
            return lambda path: path in paths
        return None

    def execute(self, context):
        scene = context.scene
        rate = scene.render.fps / scene.render.fps_base
        # the active object, and every other selected one with an action
        objs = [context.object] + [o for o in context.selected_objects
                                   if o is not context.object and o.animation_data and
                                   o.animation_data.action]
        made = []
        for obj in objs:
            new = self._one(context, obj, rate)
            if new is None:
                return {"CANCELLED"}
            made.append(new)
        if self.scene_range:
            lo = min(int(round(a.frame_range[0])) for a in made)
            hi = max(int(round(a.frame_range[1])) for a in made)
            scene.frame_start, scene.frame_end = lo, hi
        self.report({"INFO"}, ", ".join(f"{a.name}: {int(a.frame_range[1] - a.frame_range[0]) + 1}"
                                        " frames" for a in made))
        return {"FINISHED"}

    def _one(self, context, obj, rate):
        """Retime obj's action into a new one, made active; None after a
        report."""
        action = obj.animation_data.action
        mode = self.mode
        if self.velocity_kind == "FILE":
            velocity = bpy.path.abspath(self.velocity_file)
            if not os.path.isfile(velocity):
                self.report({"ERROR"}, f"{velocity or 'no velocity file'}: no such file")
                return None
        elif self.velocity_kind == "CONSTANT":
            velocity = self.velocity
        try:
            if self.velocity_kind == "CURVE":
                velocity = retime.drawn_speed(action, rate)
            elif self.velocity_kind == "WARP":
                velocity = retime.drawn_warp(action, rate)
                mode = "warp"
                if self.method == "MOVE":
                    raise ValueError("moving keys takes a speed: bake a drawn warp")
            keep = self._keep(obj, action)
            # keep-ends is the source mode's (an output-mode curve ends the
            # result itself): the default works in every mode
            keep_ends = self.keep_ends and mode == "source"
            if self.method == "MOVE":
                if mode != "source":
                    raise ValueError("moving keys needs the source mode (an output-mode curve "
                                     "may pass a time twice): bake instead")
                new = retime.move_keys(obj, action, velocity, rate=rate, keep_ends=keep_ends)
            else:
                new = retime.bake(obj, action, velocity, rate=rate, mode=mode,
                                  kernel=self.kernel, keep_ends=keep_ends,
                                  rotations=self.rotations, antialias=self.antialias,
                                  interpolation=self.interpolation, keep=keep)
        except (ValueError, RuntimeError) as e:
            self.report({"ERROR"}, str(e))
            return None
        if self.preview:
            retime.show_preview(obj, new)
            return new
        retime.end_preview(obj, apply=False)
        action.use_fake_user = True
        obj.animation_data.action = new
        return new

    def invoke(self, context, event):
        return context.window_manager.invoke_props_dialog(self)


class ANIM_OT_reparam_add_timing(bpy.types.Operator):
    """Add a timing curve to draw in the Graph Editor: the speed (1 at the
    action's ends), or the warp (the source frame at each output frame, the
    identity at first)"""

    bl_idname = "anim.reparam_add_timing"
    bl_label = "Add Timing Curve (reparam)"
    bl_options = {"REGISTER", "UNDO"}

    kind: EnumProperty(name="Curve", default="SPEED",
                       items=[("SPEED", "Speed", "reparam_speed: the speed over the action"),
                              ("WARP", "Warp", "reparam_warp: source frame over output frame")])

    @classmethod
    def poll(cls, context):
        return ANIM_OT_reparam_retime.poll(context)

    def execute(self, context):
        obj = context.object
        action = obj.animation_data.action
        f0, f1 = action.frame_range
        prop = retime.SPEED_PROP if self.kind == "SPEED" else retime.WARP_PROP
        obj[prop] = 1.0 if self.kind == "SPEED" else float(f0)
        for f, v in ((f0, 1.0), (f1, 1.0)) if self.kind == "SPEED" else ((f0, f0), (f1, f1)):
            obj[prop] = float(v)
            obj.keyframe_insert(data_path='["%s"]' % prop, frame=f)
        for kp in action.fcurves.find('["%s"]' % prop).keyframe_points:
            kp.interpolation = "LINEAR"
        self.report({"INFO"}, f"{prop}: draw it in the Graph Editor, then Retime by Velocity "
                              f"with Velocity: Drawn {self.kind.lower()}")
        return {"FINISHED"}


class ANIM_OT_reparam_preview_end(bpy.types.Operator):
    """End a preview of Retime by Velocity: apply it (the retimed action made
    active, the original kept) or discard it (the preview action removed)"""

    bl_idname = "anim.reparam_preview_end"
    bl_label = "End Preview (reparam)"
    bl_options = {"REGISTER", "UNDO"}

    apply: BoolProperty(name="Apply", default=True,
                        description="on: the previewed action becomes the active one; off: "
                                    "it is discarded")

    @classmethod
    def poll(cls, context):
        obj = context.object
        return obj is not None and retime.preview_of(obj) is not None

    def execute(self, context):
        objs = [context.object] + [o for o in context.selected_objects
                                   if o is not context.object]
        ended = [o.name for o in objs if retime.end_preview(o, apply=self.apply)]
        self.report({"INFO"}, f"{'applied' if self.apply else 'discarded'}: {', '.join(ended)}")
        return {"FINISHED"}


def _menu(self, context):
    self.layout.separator()
    self.layout.operator(ANIM_OT_reparam_retime.bl_idname)
    self.layout.operator(ANIM_OT_reparam_preview_end.bl_idname, text="Apply Preview (reparam)"
                         ).apply = True
    self.layout.operator(ANIM_OT_reparam_preview_end.bl_idname,
                         text="Discard Preview (reparam)").apply = False
    self.layout.operator(ANIM_OT_reparam_add_timing.bl_idname, text="Add Speed Curve (reparam)"
                         ).kind = "SPEED"
    self.layout.operator(ANIM_OT_reparam_add_timing.bl_idname, text="Add Warp Curve (reparam)"
                         ).kind = "WARP"


def register():
    bpy.utils.register_class(ANIM_OT_reparam_retime)
    bpy.utils.register_class(ANIM_OT_reparam_add_timing)
    bpy.utils.register_class(ANIM_OT_reparam_preview_end)
    bpy.types.GRAPH_MT_key.append(_menu)
    bpy.types.DOPESHEET_MT_key.append(_menu)


def unregister():
    bpy.types.DOPESHEET_MT_key.remove(_menu)
    bpy.types.GRAPH_MT_key.remove(_menu)
    bpy.utils.unregister_class(ANIM_OT_reparam_preview_end)
    bpy.utils.unregister_class(ANIM_OT_reparam_add_timing)
    bpy.utils.unregister_class(ANIM_OT_reparam_retime)
