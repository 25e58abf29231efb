"""autorig for Blender 3.4: rigid-skin the selected mesh, each shell (connected piece) whole to one bone.

The rig comes from an autorig rig template (+ guides): a new armature is made from the skeleton; or
from the armature the mesh is already parented to: its rest-pose bones are the joints (the chains come
from the bone hierarchy). The add-on then makes one vertex group per joint with autorig's weights and
an Armature modifier. Everything runs through the autorig Python module (bridges/python), found on
sys.path, else in the add-on preference "autorig module folder", else in $AUTORIG_MODULE_DIR (the
folder holding autorig.cpython-311-*.so, e.g. build/bridges/python). Debian's Blender ignores
PYTHONPATH unless started with --python-use-system-env.

The mesh goes over in Blender's own vertex order (mesh.vertices, polygons as n-gons), so vertex i's
groups are autorig's weights for vertex i. Templates are Y-up (as glTF and OBJ files): with "Template
up axis" Y (the default) the mesh is handed to autorig in Y-up and the bones are made in Blender's Z-up,
as Blender's OBJ and glTF importers convert. Scripts can call skin_mesh_object() and import_gltf()
(Blender's glTF importer with the numpy.bool patch Debian's numpy needs) directly.
"""

bl_info = {
    "name": "autorig rigid skin",
    "author": "autorig",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > autorig, and Object > autorig: Rigid Skin",
    "description": "Skin a mesh of rigid pieces: each piece follows exactly one bone (autorig)",
    "category": "Rigging",
}

import json
import os
import sys

import bpy
import numpy
from bpy.props import EnumProperty, FloatProperty, PointerProperty, StringProperty
from mathutils import Matrix, Quaternion, Vector

ADDON_NAME = __name__
MAX_NAME_BYTES = 63  # Blender's limit for bone and vertex group names


class AutorigMissing(RuntimeError):
    pass


def import_autorig(module_dir=None):
    """The autorig module: from sys.path, else from `module_dir`, the add-on preference or
    $AUTORIG_MODULE_DIR."""
    try:
        import autorig
        return autorig
    except ImportError:
        pass
    candidates = [module_dir]
    addon = bpy.context.preferences.addons.get(ADDON_NAME)
    if addon is not None and getattr(addon.preferences, "module_dir", ""):
        candidates.append(bpy.path.abspath(addon.preferences.module_dir))
    candidates.append(os.environ.get("AUTORIG_MODULE_DIR"))
    for folder in candidates:
        if folder and os.path.isdir(folder) and folder not in sys.path:
            sys.path.append(folder)
            try:
                import autorig
                return autorig
            except ImportError:
                sys.path.remove(folder)
    raise AutorigMissing(
        "the autorig Python module was not found: set the add-on preference 'autorig module folder' "
        "(or $AUTORIG_MODULE_DIR) to the folder holding autorig.cpython-311-*.so, e.g. build/bridges/python")


# ---- axes: autorig templates are Y-up; Blender is Z-up (as its glTF and OBJ importers convert)

def to_y_up(xyz):
    """(n, 3) Blender Z-up coordinates -> Y-up: (x, y, z) -> (x, z, -y)."""
    return numpy.stack([xyz[:, 0], xyz[:, 2], -xyz[:, 1]], axis=1)


def from_y_up(p):
    """One Y-up point -> Blender Z-up: (x, y, z) -> (x, -z, y)."""
    return Vector((p[0], -p[2], p[1]))


Y_UP_TO_Z_UP = Matrix(((1, 0, 0), (0, 0, -1), (0, 1, 0)))


# ---- what Blender holds, as arrays

def mesh_arrays(mesh):
    """positions (n, 3) float64 and faces (flat vertex indices, face sizes) in Blender's own order:
    mesh.vertices, and mesh.polygons with their loops as n-gons."""
    n = len(mesh.vertices)
    co = numpy.empty(n * 3, dtype=numpy.float32)
    mesh.vertices.foreach_get("co", co)
    count = len(mesh.polygons)
    starts = numpy.empty(count, dtype=numpy.int64)
    totals = numpy.empty(count, dtype=numpy.int64)
    mesh.polygons.foreach_get("loop_start", starts)
    mesh.polygons.foreach_get("loop_total", totals)
    loop_vertex = numpy.empty(len(mesh.loops), dtype=numpy.int64)
    mesh.loops.foreach_get("vertex_index", loop_vertex)
    first = numpy.cumsum(totals) - totals
    corner = numpy.arange(int(totals.sum()), dtype=numpy.int64)
    loops = corner - numpy.repeat(first, totals) + numpy.repeat(starts, totals)
    return co.reshape(n, 3).astype(numpy.float64), loop_vertex[loops], totals


def transform_points(matrix, xyz):
    m = numpy.array(matrix, dtype=numpy.float64)
    return xyz @ m[:3, :3].T + m[:3, 3]


def armature_joints(armature_object):
    """The armature's rest-pose bones as autorig joints: names, parent names, head positions and
    orientations [x, y, z, w] in armature space, deform flags."""
    bones = armature_object.data.bones
    names = [b.name for b in bones]
    parents = [b.parent.name if b.parent else None for b in bones]
    positions = [tuple(b.head_local) for b in bones]
    orientations = []
    for b in bones:
        q = b.matrix_local.to_quaternion()
        orientations.append((q.x, q.y, q.z, q.w))
    deform = [b.use_deform for b in bones]
    return names, parents, positions, orientations, deform


def parent_armature(mesh_object):
    """The armature a mesh is parented to, else the one its Armature modifier uses."""
    if mesh_object.parent is not None and mesh_object.parent.type == 'ARMATURE':
        return mesh_object.parent
    for m in mesh_object.modifiers:
        if m.type == 'ARMATURE' and m.object is not None:
            return m.object
    return None


# ---- what autorig gives, into Blender

def check_names(names):
    for name in names:
        if len(name.encode("utf-8")) > MAX_NAME_BYTES:
            raise ValueError(f"joint name '{name}' is longer than Blender's {MAX_NAME_BYTES} bytes for bone names")


def build_armature(skeleton, mesh_object, y_up):
    """A new armature object from an autorig skeleton dict, in the mesh's space (same world matrix)."""
    joints = skeleton["joints"]
    check_names(j["id"] for j in joints)
    name = (skeleton.get("name") or mesh_object.name) + "_rig"
    data = bpy.data.armatures.new(name)
    arm = bpy.data.objects.new(name, data)
    for collection in mesh_object.users_collection or [bpy.context.scene.collection]:
        collection.objects.link(arm)
    arm.matrix_world = mesh_object.matrix_world.copy()

    convert = from_y_up if y_up else (lambda p: Vector(p))
    heads = {j["id"]: convert(j["position"]) for j in joints}
    size = max((max(h) - min(h) for h in zip(*[tuple(v) for v in heads.values()])), default=1.0) or 1.0
    axis_index = {"x": 0, "y": 1, "z": 2}
    up_text = skeleton.get("axes", {}).get("up", "y")
    up_local = Vector((0.0, 0.0, 0.0))
    up_local[axis_index[up_text[-1]]] = -1.0 if up_text.startswith("-") else 1.0

    view_layer = bpy.context.view_layer
    previous_active = view_layer.objects.active
    view_layer.objects.active = arm
    bpy.ops.object.mode_set(mode='EDIT')
    try:
        edit = data.edit_bones
        for j in joints:
            bone = edit.new(j["id"])
            head = heads[j["id"]]
            bone.head = head
            tail = None
            if j["next"] != j["id"] and (heads[j["next"]] - head).length > 1e-6 * size:
                tail = heads[j["next"]]
            elif j["parent"] is not None and (head - heads[j["parent"]]).length > 1e-6 * size:
                d = head - heads[j["parent"]]
                tail = head + d.normalized() * max(d.length * 0.5, 1e-3 * size)
            else:
                tail = head + Vector((0.0, 0.0, 0.05 * size))
            bone.tail = tail
            q = j["orientation"]
            up = Quaternion((q[3], q[0], q[1], q[2])) @ up_local
            if y_up:
                up = Y_UP_TO_Z_UP @ up
            if up.cross(bone.tail - bone.head).length > 1e-6:
                bone.align_roll(up)
            bone.use_deform = bool(j.get("deform", True))
            if j["parent"] is not None:
                bone.parent = edit[j["parent"]]
                bone.use_connect = False
    finally:
        bpy.ops.object.mode_set(mode='OBJECT')
        view_layer.objects.active = previous_active
    return arm


def apply_weights(mesh_object, armature_object, joint_names, vertex_weights):
    """One vertex group per joint that has vertices (existing groups of those names are replaced, other
    groups kept) and an Armature modifier on `armature_object`."""
    check_names(joint_names)
    for name in joint_names:
        group = mesh_object.vertex_groups.get(name)
        if group is not None:
            mesh_object.vertex_groups.remove(group)
    by_joint = {}
    for v, influences in enumerate(vertex_weights):
        for joint, weight in influences:
            by_joint.setdefault(joint, {}).setdefault(weight, []).append(v)
    for joint in sorted(by_joint):
        group = mesh_object.vertex_groups.new(name=joint_names[joint])
        for weight, vertices in by_joint[joint].items():
            group.add(vertices, weight, 'REPLACE')
    modifier = next((m for m in mesh_object.modifiers if m.type == 'ARMATURE' and m.object == armature_object), None)
    if modifier is None:
        modifier = mesh_object.modifiers.new("autorig", 'ARMATURE')
        modifier.object = armature_object
    modifier.use_vertex_groups = True
    modifier.use_bone_envelopes = False
    modifier.use_deform_preserve_volume = False
    return modifier


def skin_mesh_object(mesh_object, template=None, guides="", armature_object=None, strategy=None,
                     overrides=None, review_threshold=0.5, y_up=True, module_dir=None, mode="auto"):
    """Skins `mesh_object` to a rig built from `template` (+ `guides`), making a new armature, or to
    `armature_object`'s rest-pose bones (by default the armature the mesh is parented to when no
    template is given). `mode`: "auto" (each piece whole on one bone, except pieces whose skin bends
    at a joint, which get weights blended over several bones), "rigid" or "smooth". Returns (armature
    object, autorig.SkinResult)."""
    autorig = import_autorig(module_dir)
    if mesh_object is None or mesh_object.type != 'MESH':
        raise ValueError("select a mesh object")
    positions, face_vertices, face_sizes = mesh_arrays(mesh_object.data)
    if template:
        rig = autorig.load_rig(bpy.path.abspath(template), bpy.path.abspath(guides) if guides else "")
        points = to_y_up(positions) if y_up else positions
    else:
        armature_object = armature_object or parent_armature(mesh_object)
        if armature_object is None or armature_object.type != 'ARMATURE':
            raise ValueError(f"'{mesh_object.name}' is not parented to an armature; give a rig template")
        names, parents, joint_positions, orientations, deform = armature_joints(armature_object)
        rig = autorig.rig_from_joints(names, parents, joint_positions, orientations, deform=deform,
                                      name=armature_object.name)
        # The mesh in the armature's space, where the bones' rest heads are.
        to_armature = armature_object.matrix_world.inverted() @ mesh_object.matrix_world
        points = transform_points(to_armature, positions)
    result = autorig.rigid_skin(points, face_vertices, rig, strategy=strategy or None,
                                review_threshold=review_threshold,
                                overrides=bpy.path.abspath(overrides) if overrides else None,
                                face_sizes=face_sizes, name=mesh_object.name, mode=mode)
    if template:
        armature_object = build_armature(result.skeleton(), mesh_object, y_up)
        world = mesh_object.matrix_world.copy()
        mesh_object.parent = armature_object
        mesh_object.matrix_parent_inverse = armature_object.matrix_world.inverted()
        mesh_object.matrix_world = world
    apply_weights(mesh_object, armature_object, rig.joint_names, result.vertex_weights())
    text = bpy.data.texts.get("autorig_report.json") or bpy.data.texts.new("autorig_report.json")
    text.from_string(json.dumps(result.report(), indent=2))
    return armature_object, result


# ---- glTF: Debian's Blender 3.4 importer and Debian's numpy

def patch_numpy_for_gltf():
    """Blender 3.4's glTF importer uses numpy.bool, an alias numpy 1.24 (Debian's) removed: give it
    back as the builtin bool it was, only where numpy lacks it. Returns True when it patched."""
    if "bool" in numpy.__dict__:
        return False
    numpy.bool = bool
    return True


def import_gltf(filepath, **options):
    """Blender's glTF importer (bpy.ops.import_scene.gltf) with the numpy patch applied first.
    Returns the objects it made."""
    patch_numpy_for_gltf()
    before = set(bpy.data.objects)
    bpy.ops.import_scene.gltf(filepath=filepath, **options)
    return [o for o in bpy.data.objects if o not in before]


# ---- user interface

def strategy_items(self, context):
    try:
        autorig = import_autorig()
    except AutorigMissing:
        return [("DEFAULT", "default", "the autorig module is not loaded")]
    return [("DEFAULT", "default", "autorig's default strategy")] + [
        (s["name"], s["name"], s["help"]) for s in autorig.strategies()]


class AutorigSettings(bpy.types.PropertyGroup):
    source: EnumProperty(
        name="Rig", items=[('TEMPLATE', "Rig template", "Build a new armature from an autorig rig template"),
                           ('ARMATURE', "Parent armature", "Use the rest-pose bones of the armature the mesh is parented to")])
    template: StringProperty(name="Template", subtype='FILE_PATH', description="autorig rig template (JSON)")
    guides: StringProperty(name="Guides", subtype='FILE_PATH', description="Guides file (JSON), optional")
    overrides: StringProperty(name="Overrides", subtype='FILE_PATH', description="Manual fixes (JSON), optional")
    strategy: EnumProperty(name="Strategy", items=strategy_items)
    review_threshold: FloatProperty(name="Review threshold", default=0.5, min=0.0, max=1.0)
    mode: EnumProperty(
        name="Mode", default='AUTO',
        items=[('AUTO', "Auto", "Each piece whole on one bone, except pieces whose skin bends at a joint: "
                                "those get weights blended over several bones"),
               ('RIGID', "Rigid", "Every piece whole on one bone"),
               ('SMOOTH', "Smooth", "Every piece blended over the bones near it")])
    up_axis: EnumProperty(name="Template up axis", default='Y',
                          items=[('Y', "Y up", "Template in Y-up (glTF, OBJ): converted to Blender's Z-up"),
                                 ('Z', "Z up", "Template already in the mesh's own coordinates")])


class OBJECT_OT_autorig_skin(bpy.types.Operator):
    """Skin the selected mesh with autorig: every rigid piece follows exactly one bone, skin that bends
    gets blended weights"""
    bl_idname = "object.autorig_skin"
    bl_label = "autorig: Skin"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return context.active_object is not None and context.active_object.type == 'MESH' and context.mode == 'OBJECT'

    def execute(self, context):
        s = context.scene.autorig
        try:
            autorig = import_autorig()
            arm, result = skin_mesh_object(
                context.active_object, template=s.template if s.source == 'TEMPLATE' else None, guides=s.guides,
                strategy=None if s.strategy == "DEFAULT" else s.strategy, overrides=s.overrides or None, review_threshold=s.review_threshold,
                y_up=s.up_axis == 'Y', mode=s.mode.lower())
        except AutorigMissing as e:
            self.report({'ERROR'}, str(e))
            return {'CANCELLED'}
        except Exception as e:  # autorig.Error carries the CLI's message
            if type(e).__module__ == "autorig" or isinstance(e, ValueError):
                self.report({'ERROR'}, str(e))
                return {'CANCELLED'}
            raise
        flagged = len(result.flagged)
        smooth = len(result.smooth_shells)
        self.report({'INFO'}, f"autorig: {len(result.shells)} shells on {len(result.rig)} joints ({result.strategy}); "
                              f"{smooth} smooth; {flagged} flagged for review (see the text 'autorig_report.json')")
        return {'FINISHED'}


class VIEW3D_PT_autorig(bpy.types.Panel):
    bl_label = "autorig"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "autorig"

    def draw(self, context):
        s = context.scene.autorig
        layout = self.layout
        layout.prop(s, "source")
        if s.source == 'TEMPLATE':
            layout.prop(s, "template")
            layout.prop(s, "guides")
            layout.prop(s, "up_axis")
        layout.prop(s, "mode")
        layout.prop(s, "strategy")
        layout.prop(s, "review_threshold")
        layout.prop(s, "overrides")
        layout.operator(OBJECT_OT_autorig_skin.bl_idname)


class AutorigPreferences(bpy.types.AddonPreferences):
    bl_idname = ADDON_NAME
    module_dir: StringProperty(name="autorig module folder", subtype='DIR_PATH',
                               description="Folder holding autorig.cpython-311-*.so (e.g. build/bridges/python)")

    def draw(self, context):
        self.layout.prop(self, "module_dir")


def menu_entry(self, context):
    self.layout.operator(OBJECT_OT_autorig_skin.bl_idname)


classes = (AutorigSettings, OBJECT_OT_autorig_skin, VIEW3D_PT_autorig, AutorigPreferences)


def register():
    patch_numpy_for_gltf()  # so that File > Import > glTF 2.0 works too while the add-on is enabled
    for c in classes:
        bpy.utils.register_class(c)
    bpy.types.Scene.autorig = PointerProperty(type=AutorigSettings)
    bpy.types.VIEW3D_MT_object.append(menu_entry)


def unregister():
    bpy.types.VIEW3D_MT_object.remove(menu_entry)
    del bpy.types.Scene.autorig
    for c in reversed(classes):
        bpy.utils.unregister_class(c)


if __name__ == "__main__":
    register()
