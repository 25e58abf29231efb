"""autorig for Blender 3.4: rigid-skin the selected mesh, each shell (connected piece) whole to one bone.

The rig comes from an autorig rig template (+ guides): a new armature is made from the skeleton; or
from the armature the mesh is already parented to: its rest-pose bones are the joints (the chains come
from the bone hierarchy). The add-on then makes one vertex group per joint with autorig's weights and
an Armature modifier. Everything runs through the autorig Python module (bridges/python), found on
sys.path, else in the add-on preference "autorig module folder", else in $AUTORIG_MODULE_DIR (the
folder holding autorig.cpython-311-*.so, e.g. build/bridges/python). Debian's Blender ignores
PYTHONPATH unless started with --python-use-system-env.

The mesh goes over in Blender's own vertex order (mesh.vertices, polygons as n-gons), so vertex i's
groups are autorig's weights for vertex i, and in world space (the object's world matrix applied: an
OBJ or glTF importer's Y-up -> Z-up turn sits in the object, not in its vertices). Templates are Y-up
(as glTF and OBJ files): with "Template up axis" Y (the default) the world-space mesh is handed to
autorig in Y-up and the bones are made in Blender's Z-up world. Running it again on the same mesh
replaces what the last run made (the armature, its Armature modifier and vertex groups, all marked with
the custom property "autorig"). Bones are named for Blender by default (arm_L_elbow -> arm_elbow.L,
so that X-mirror and Paste Flipped work), and a chain's end joint (finger_L_end) is the tail of its
parent's bone, not a bone of its own. Scripts can call skin_mesh_object() and import_gltf() directly.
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
MARK = "autorig"  # custom property on the armature the add-on made (its value: the template)
MESH_ARMATURE = "autorig_armature"  # on the mesh: the armature the add-on made for it
MESH_GROUPS = "autorig_groups"  # on the mesh: the names of the vertex groups the add-on made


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


SEPARATORS = "_.- "


def _differing_part(a, b):
    """Where two ids differ, widened to whole separator-bounded tokens: (start, end in a, end in b),
    or None when one of the two differing parts is empty."""
    p = 0
    while p < min(len(a), len(b)) and a[p] == b[p]:
        p += 1
    s = 0
    while s < min(len(a), len(b)) - p and a[-1 - s] == b[-1 - s]:
        s += 1
    if any(c in SEPARATORS for c in a):
        while p > 0 and a[p - 1] not in SEPARATORS:
            p -= 1
        while s > 0 and a[len(a) - s] not in SEPARATORS:
            s -= 1
    if p >= len(a) - s or p >= len(b) - s:
        return None
    return p, len(a) - s, len(b) - s


def side_labels(joints):
    """The labels the naming pattern put in left and right joint ids ("L", "R" by default), found as
    the token most often swapped between a left and a right id; None when there is no pair."""
    left = [j["id"] for j in joints if j.get("side") == "left"]
    right = [j["id"] for j in joints if j.get("side") == "right"]
    counts = {}
    for a in left:
        for b in right:
            part = _differing_part(a, b)
            if part is not None:
                key = (a[part[0]:part[1]], b[part[0]:part[2]])
                counts[key] = counts.get(key, 0) + 1
    if not counts:
        return None
    return max(sorted(counts), key=lambda k: counts[k])


def _token_positions(name, token):
    """Starts of `token` in `name` as a whole separator-bounded part."""
    out, start = [], name.find(token)
    while start >= 0:
        end = start + len(token)
        if (start == 0 or name[start - 1] in SEPARATORS) and (end == len(name) or name[end] in SEPARATORS):
            out.append(start)
        start = name.find(token, start + 1)
    return out


def _without_token(name, start, length):
    """`name` without the token at `start` and one separator next to it."""
    end = start + length
    if end < len(name):
        return name[:start] + name[end + 1:]
    return name[:max(start - 1, 0)] + name[end:]


def blender_bone_names(skeleton):
    """autorig joint id -> a name Blender mirrors: the side label of a left or right joint moves to a
    .L/.R suffix (arm_L_elbow -> arm_elbow.L, hand_index_R_1 -> hand_index_1.R); centre joints keep
    their ids. Raises ValueError when two joints would get the same name."""
    joints = skeleton["joints"]
    ids = {j["id"] for j in joints}
    labels = side_labels(joints)
    names = {}
    for j in joints:
        side = j.get("side")
        if side not in ("left", "right"):
            names[j["id"]] = j["id"]
            continue
        own, other = (labels if side == "left" else tuple(reversed(labels))) if labels else (None, None)
        name = j["id"]
        positions = _token_positions(name, own) if own else []
        # The occurrence whose swap gives the mirror joint's id, else the last one.
        mirrored = [p for p in positions if name[:p] + other + name[p + len(own):] in ids]
        if mirrored or positions:
            name = _without_token(name, (mirrored or positions)[-1], len(own))
        names[j["id"]] = name + (".L" if side == "left" else ".R")
    seen = {}
    for joint, name in names.items():
        if name in seen:
            raise ValueError(f"Blender bone names: joints '{seen[name]}' and '{joint}' would both be "
                             f"'{name}'; use bone names 'autorig'")
        seen[name] = joint
    return names


def own_armature(mesh_object):
    """The armature an earlier run made for this mesh (marked with MARK), else None."""
    candidates = [mesh_object.get(MESH_ARMATURE), mesh_object.parent]
    candidates += [m.object for m in mesh_object.modifiers if m.type == 'ARMATURE']
    for c in candidates:
        if isinstance(c, bpy.types.Object) and c.type == 'ARMATURE' and c.get(MARK) is not None:
            return c
    return None


def new_armature(name, mesh_object):
    data = bpy.data.armatures.new(name)
    arm = bpy.data.objects.new(name, data)
    for collection in mesh_object.users_collection or [bpy.context.scene.collection]:
        collection.objects.link(arm)
    return arm


def mirror_right_rolls(edit_bones, right, size):
    """Blender's mirror convention: a right bone that mirrors a left one across X (head and tail) has
    the negated roll of its .L twin, as X-mirror editing keeps it and Paste Flipped expects. (A
    template's mirrored module turns the right side's frames the other way about the bone.)"""
    for bone in edit_bones:
        twin = edit_bones.get(bpy.utils.flip_name(bone.name))
        if bone.name not in right or twin is None or twin == bone:
            continue
        mirrored = all((Vector((-a.x, a.y, a.z)) - b).length < 1e-5 * size
                       for a, b in ((twin.head, bone.head), (twin.tail, bone.tail)))
        if mirrored:
            bone.roll = -twin.roll


def build_armature(skeleton, mesh_object, y_up, bone_names=None, reuse=None, template="", mirror_rolls=False,
                   weighted=(), end_markers=()):
    """The armature of an autorig skeleton dict, its joints placed in world space (Z-up when y_up):
    a new armature object at the origin, or `reuse` (an armature an earlier run made) with its bones
    made anew in its own space. `bone_names` maps joint ids to bone names (default: the ids). A
    chain's end marker (`end_markers`, the ids autorig marks: Rig.chain_end_markers) gets no bone: it
    is the tail of its parent's bone (unless it is in `weighted`, the ids of the joints that carry
    weight: an override or u_direction may put a shell on one). `mirror_rolls`: right bones that
    mirror a left bone get its negated roll (Blender's mirror convention)."""
    joints = skeleton["joints"]
    bone_names = bone_names or {j["id"]: j["id"] for j in joints}
    markers = set(end_markers) - set(weighted)
    check_names(bone_names[j["id"]] for j in joints)
    name = (skeleton.get("name") or mesh_object.name) + "_rig"
    arm = reuse or new_armature(name, mesh_object)
    arm[MARK] = template or skeleton.get("name") or "autorig"
    data = arm.data
    to_local = arm.matrix_world.inverted()
    turn = to_local.to_3x3() @ (Y_UP_TO_Z_UP if y_up else Matrix.Identity(3))

    convert = from_y_up if y_up else (lambda p: Vector(p))
    heads = {j["id"]: to_local @ convert(j["position"]) for j in joints}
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
        for bone in list(edit):
            edit.remove(bone)
        for j in joints:
            if j["id"] in markers:
                continue
            bone = edit.new(bone_names[j["id"]])
            head = heads[j["id"]]
            bone.head = head
            tail = None
            if j["next"] != j["id"] and (heads[j["next"]] - head).length > 1e-6 * size:
                tail = heads[j["next"]]  # for a chain's last bone: its end marker
            elif j["parent"] is not None and (head - heads[j["parent"]]).length > 1e-6 * size:
                d = head - heads[j["parent"]]
                tail = head + d.normalized() * max(d.length * 0.5, 1e-3 * size)
            else:
                tail = head + Vector((0.0, 0.0, 0.05 * size))
            bone.tail = tail
            q = j["orientation"]
            up = turn @ (Quaternion((q[3], q[0], q[1], q[2])) @ up_local)
            if up.cross(bone.tail - bone.head).length > 1e-6:
                bone.align_roll(up)
            bone.use_deform = bool(j.get("deform", True))
            if j["parent"] is not None:
                bone.parent = edit[bone_names[j["parent"]]]
                bone.use_connect = False
        if mirror_rolls:
            mirror_right_rolls(edit, {bone_names[j["id"]] for j in joints if j.get("side") == "right"}, size)
    finally:
        bpy.ops.object.mode_set(mode='OBJECT')
        view_layer.objects.active = previous_active
    return arm


def apply_weights(mesh_object, armature_object, group_names, vertex_weights):
    """One vertex group per joint that has vertices (groups of those names, and the groups an earlier
    run made, are replaced; other groups kept) and one Armature modifier on `armature_object` (an
    earlier run's modifier is reused, duplicates removed)."""
    check_names(group_names)
    stale = set(group_names) | set(mesh_object.get(MESH_GROUPS, []))
    for name in stale:
        group = mesh_object.vertex_groups.get(name)
        if group is not None:
            mesh_object.vertex_groups.remove(group)
    by_joint = {}
    for v, influences in enumerate(vertex_weights):
        for joint, weight in influences:
            by_joint.setdefault(joint, {}).setdefault(weight, []).append(v)
    made = []
    for joint in sorted(by_joint):
        group = mesh_object.vertex_groups.new(name=group_names[joint])
        made.append(group.name)
        for weight, vertices in by_joint[joint].items():
            group.add(vertices, weight, 'REPLACE')
    mesh_object[MESH_GROUPS] = made
    ours = [m for m in mesh_object.modifiers if m.type == 'ARMATURE' and
            (m.object == armature_object or (m.name.startswith("autorig") and
                                             (m.object is None or m.object.get(MARK) is not None)))]
    modifier = ours[0] if ours else mesh_object.modifiers.new("autorig", 'ARMATURE')
    for extra in ours[1:]:
        mesh_object.modifiers.remove(extra)
    modifier.object = armature_object
    modifier.use_vertex_groups = True
    modifier.use_bone_envelopes = False
    modifier.use_deform_preserve_volume = False
    return modifier


def world_positions(mesh_object, positions):
    """The mesh's vertices in world space: an importer's axis turn lives in the object's matrix."""
    return transform_points(mesh_object.matrix_world, positions)


def skin_mesh_object(mesh_object, template=None, guides="", armature_object=None, strategy=None,
                     overrides=None, review_threshold=0.5, y_up=True, module_dir=None, mode="auto",
                     bone_names="blender", mesh_scale=None):
    """Skins `mesh_object` to a rig built from `template` (+ `guides`), making an armature (or
    rebuilding the one an earlier run made for this mesh), or to `armature_object`'s rest-pose bones
    (by default the armature the mesh is parented to when no template is given). `mode`: "auto" (each
    piece whole on one bone, except pieces whose skin bends at a joint, which get weights blended over
    several bones), "rigid" or "smooth". `bone_names` (template only): "blender" (.L/.R suffixes) or
    "autorig" (the template's joint ids). A mesh in other units than the template (a scene in metres,
    a template in centimetres) is refused with the mesh_scale that fits it (100 there): give it to
    skin the mesh at that scale, the armature then made in the mesh's units. Returns (armature
    object, autorig.SkinResult); the result's unmatched_overrides lists the overrides that matched no
    shell."""
    autorig = import_autorig(module_dir)
    if mesh_object is None or mesh_object.type != 'MESH':
        raise ValueError("select a mesh object")
    if bone_names not in ("blender", "autorig"):
        raise ValueError(f"bone_names is '{bone_names}': expected 'blender' or 'autorig'")
    positions, face_vertices, face_sizes = mesh_arrays(mesh_object.data)
    if template:
        rig = autorig.load_rig(bpy.path.abspath(template), bpy.path.abspath(guides) if guides else "")
        world = world_positions(mesh_object, positions)
        points = to_y_up(world) if y_up else world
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
    # A template given in Blender's Z-up (y_up False) is not asked about its up axis.
    placement = {"mesh_scale": mesh_scale, "mesh_up": None if y_up else "y"} if template else {}
    result = autorig.rigid_skin(points, face_vertices, rig, strategy=strategy or None,
                                review_threshold=review_threshold,
                                overrides=bpy.path.abspath(overrides) if overrides else None,
                                face_sizes=face_sizes, name=mesh_object.name, mode=mode, **placement)
    names = {n: n for n in rig.joint_names}
    vertex_weights = result.vertex_weights()
    if template:
        skeleton = result.skeleton()
        if bone_names == "blender":
            names = blender_bone_names(skeleton)
        armature_object = build_armature(skeleton, mesh_object, y_up, names, reuse=own_armature(mesh_object),
                                         template=template, mirror_rolls=bone_names == "blender",
                                         weighted={rig.joint_names[j] for w in vertex_weights for j, _ in w},
                                         end_markers=result.rig.chain_end_markers)
        world = mesh_object.matrix_world.copy()
        mesh_object.parent = armature_object
        mesh_object.matrix_parent_inverse = armature_object.matrix_world.inverted()
        mesh_object.matrix_world = world
        mesh_object[MESH_ARMATURE] = armature_object
    apply_weights(mesh_object, armature_object, [names[n] for n in rig.joint_names], vertex_weights)
    report = result.report()
    report["unmatched_overrides"] = list(result.unmatched_overrides)
    if any(k != v for k, v in names.items()):
        report["bone_names"] = names
    text = bpy.data.texts.get("autorig_report.json") or bpy.data.texts.new("autorig_report.json")
    text.from_string(json.dumps(report, indent=2))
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
    mesh_scale: FloatProperty(
        name="Mesh scale", default=0.0, min=0.0,
        description="The factor that takes the mesh into the template's units (100 for a scene in metres "
                    "and a template in centimetres); 0 checks that they match")
    up_axis: EnumProperty(name="Template up axis", default='Y',
                          items=[('Y', "Y up", "Template in Y-up (glTF, OBJ): converted to Blender's Z-up"),
                                 ('Z', "Z up", "Template already in Blender's world coordinates")])
    bone_names: EnumProperty(
        name="Bone names", default='BLENDER',
        items=[('BLENDER', "Blender (.L/.R)", "Side labels become .L/.R suffixes (arm_L_elbow -> arm_elbow.L), "
                                              "so that X-mirror and Paste Flipped work"),
               ('AUTORIG', "autorig", "The template's joint ids, as the CLI writes them")])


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
                y_up=s.up_axis == 'Y', mode=s.mode.lower(), bone_names=s.bone_names.lower(),
                mesh_scale=s.mesh_scale or None)
        except AutorigMissing as e:
            self.report({'ERROR'}, str(e))
            return {'CANCELLED'}
        except Exception as e:  # autorig.Error carries the CLI's message
            if type(e).__module__ == "autorig" or isinstance(e, ValueError):
                self.report({'ERROR'}, str(e))
                return {'CANCELLED'}
            raise
        for message in result.unmatched_overrides:
            self.report({'WARNING'}, "autorig: " + message)
        flagged = len(result.flagged)
        smooth = len(result.smooth_shells)
        self.report({'INFO'}, f"autorig: {len(result.shells)} shells on {len(result.rig)} joints ({result.strategy}); "
                              f"{smooth} smooth; {flagged} flagged for review; "
                              f"{len(result.unmatched_overrides)} overrides matched no shell "
                              "(see the text 'autorig_report.json')")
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
            layout.prop(s, "mesh_scale")
            layout.prop(s, "bone_names")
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
