"""Retime an action by a velocity curve, through the reparam library.

Graph Editor and Dope Sheet: Key > Retime by Velocity (reparam). The
active object's action is retimed into a new action (NAME.retimed, made
active; the original is kept with a fake user): baked, a key at every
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
                                ("FILE", "File", "a velocity file: TIME VELOCITY lines")],
        default="CONSTANT")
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

    @classmethod
    def poll(cls, context):
        obj = context.object
        return obj is not None and obj.animation_data is not None and \
            obj.animation_data.action is not None

    def execute(self, context):
        obj = context.object
        action = obj.animation_data.action
        scene = context.scene
        rate = scene.render.fps / scene.render.fps_base
        if self.velocity_kind == "FILE":
            velocity = bpy.path.abspath(self.velocity_file)
            if not os.path.isfile(velocity):
                self.report({"ERROR"}, f"{velocity or 'no velocity file'}: no such file")
                return {"CANCELLED"}
        else:
            velocity = self.velocity
        try:
            # keep-ends is the source mode's (an output-mode curve ends the
            # result itself): the default works in every mode
            keep_ends = self.keep_ends and self.mode == "source"
            if self.method == "MOVE":
                if self.mode != "source":
                    raise ValueError("moving keys needs the source mode (an output-mode curve "
                                     "may pass a time twice): bake instead")
                new = retime.move_keys(obj, action, velocity, rate=rate, keep_ends=keep_ends)
            else:
                new = retime.bake(obj, action, velocity, rate=rate, mode=self.mode,
                                  kernel=self.kernel, keep_ends=keep_ends,
                                  rotations=self.rotations, antialias=self.antialias,
                                  interpolation=self.interpolation)
        except (ValueError, RuntimeError) as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        action.use_fake_user = True
        obj.animation_data.action = new
        if self.scene_range:
            scene.frame_start, scene.frame_end = (int(round(f)) for f in new.frame_range)
        self.report({"INFO"}, f"{new.name}: {int(new.frame_range[1] - new.frame_range[0]) + 1} "
                              f"frames from {action.name}")
        return {"FINISHED"}

    def invoke(self, context, event):
        return context.window_manager.invoke_props_dialog(self)


def _menu(self, context):
    self.layout.separator()
    self.layout.operator(ANIM_OT_reparam_retime.bl_idname)


def register():
    bpy.utils.register_class(ANIM_OT_reparam_retime)
    bpy.types.GRAPH_MT_key.append(_menu)
    bpy.types.DOPESHEET_MT_key.append(_menu)


def unregister():
    bpy.types.DOPESHEET_MT_key.remove(_menu)
    bpy.types.GRAPH_MT_key.remove(_menu)
    bpy.utils.unregister_class(ANIM_OT_reparam_retime)
