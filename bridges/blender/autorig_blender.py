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

build_rig() (and the panel's "Build Control Rig") makes autorig's control rig: the deform bones plus
one bone per control of the skeleton's "controls" section (custom shapes in the hidden collection
"autorig_shapes", bone groups for the colours, attributes as custom properties), with Copy Transforms
(FK), IK (with a pole angle that keeps the rest pose), Copy Rotation (orient, a head's follow) and the
IK/FK switches as drivers on the constraints' influence; the "drivers" section (twist, orient) too.
It keeps the skeleton's controls on the armature (custom property "autorig_controls"), for
switch_ik_fk() (and the pose-mode operator "autorig: Switch IK/FK"): a switch that first matches the
IK or FK controls onto the current pose (to IK also the chain's own channels, the IK solver's start),
so that the limb does not jump.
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

import functools
import json
import math
import os
import sys
import zlib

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


def new_armature(name, mesh_object=None):
    """A new armature object, in the mesh's collections (the scene's without a mesh)."""
    data = bpy.data.armatures.new(name)
    arm = bpy.data.objects.new(name, data)
    collections = mesh_object.users_collection if mesh_object is not None else ()
    for collection in collections or [bpy.context.scene.collection]:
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


def _axis_vector(text):
    """An axis name of the skeleton's "axes" ("x", "-y", ...) as a unit vector."""
    v = Vector((0.0, 0.0, 0.0))
    v["xyz".index(text[-1])] = -1.0 if text.startswith("-") else 1.0
    return v


class SkeletonSpace:
    """autorig's world (Y-up when y_up) -> an armature's own space: points, and the axes of a joint's
    or control's orientation (quaternion [x, y, z, w]); aim_local / up_local are the skeleton's
    "axes" (which local axis aims at the next joint, which one is up)."""

    def __init__(self, arm, skeleton, y_up):
        self.to_local = arm.matrix_world.inverted()
        self.turn = self.to_local.to_3x3() @ (Y_UP_TO_Z_UP if y_up else Matrix.Identity(3))
        self.convert = from_y_up if y_up else (lambda p: Vector(p))
        axes = skeleton.get("axes", {})
        self.aim_local = _axis_vector(axes.get("aim", "x"))
        self.up_local = _axis_vector(axes.get("up", "y"))

    def point(self, p):
        return self.to_local @ self.convert(p)

    def axis(self, q, local):
        """The local axis `local` of orientation q, in armature space."""
        return self.turn @ (Quaternion((q[3], q[0], q[1], q[2])) @ local)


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
    name = (skeleton.get("name") or (mesh_object.name if mesh_object is not None else "autorig")) + "_rig"
    arm = reuse or new_armature(name, mesh_object)
    arm[MARK] = template or skeleton.get("name") or "autorig"
    data = arm.data
    space = SkeletonSpace(arm, skeleton, y_up)
    heads = {j["id"]: space.point(j["position"]) for j in joints}
    size = max((max(h) - min(h) for h in zip(*[tuple(v) for v in heads.values()])), default=1.0) or 1.0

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
            up = space.axis(j["orientation"], space.up_local)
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


# ---- control rig: the "controls" and "drivers" sections of a skeleton, as bones and constraints

SHAPES_COLLECTION = "autorig_shapes"
CONTROL_LAYER, DEFORM_LAYER, HELPER_LAYER = 0, 1, 31  # armature layers of the three kinds of bones


def _circle(n, radius=1.0, height=0.0, plane="xz"):
    """n points on a circle about the bone's Y axis (plane "xz"), or in another plane."""
    out = []
    for i in range(n):
        a = 2.0 * math.pi * i / n
        u, v = radius * math.cos(a), radius * math.sin(a)
        out.append({"xz": (u, height, v), "xy": (u, v, height), "yz": (height, u, v)}[plane])
    return out


def _loop(start, count):
    return [(start + i, start + (i + 1) % count) for i in range(count)]


def shape_lines(kind):
    """A wire shape of radius about 1 in bone space (Y along the bone): (points, edges)."""
    if kind == "circle":
        return _circle(32), _loop(0, 32)
    if kind == "square":
        return [(-1, 0, -1), (1, 0, -1), (1, 0, 1), (-1, 0, 1)], _loop(0, 4)
    if kind == "box":
        points = [(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
        edges = [(a, b) for a in range(8) for b in range(a + 1, 8)
                 if sum(p != q for p, q in zip(points[a], points[b])) == 1]
        return [tuple(0.7 * c for c in p) for p in points], edges
    if kind == "sphere":
        points, edges = [], []
        for plane in ("xz", "xy", "yz"):
            edges += _loop(len(points), 24)
            points += _circle(24, plane=plane)
        return points, edges
    if kind == "diamond":
        points = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
        edges = [(a, b) for a in range(6) for b in range(a + 1, 6) if a // 2 != b // 2]
        return [tuple(0.6 * c for c in p) for p in points], edges
    if kind == "arrows":
        # Four arrows in the XZ plane, out from the centre.
        points, edges = [], []
        for dx, dz in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            px, pz = -dz, dx  # across the arrow
            base = len(points)
            points += [(0.2 * dx, 0, 0.2 * dz), (dx, 0, dz),
                       (0.75 * dx + 0.15 * px, 0, 0.75 * dz + 0.15 * pz),
                       (0.75 * dx - 0.15 * px, 0, 0.75 * dz - 0.15 * pz)]
            edges += [(base, base + 1), (base + 1, base + 2), (base + 1, base + 3)]
        return points, edges
    if kind == "gear":
        # A toothed ring: 8 teeth, 4 points each.
        points = []
        for i in range(32):
            a = 2.0 * math.pi * (i - 0.5) / 32
            r = 1.0 if (i // 2) % 2 == 0 else 0.75
            points.append((r * math.cos(a), 0, r * math.sin(a)))
        return points, _loop(0, 32)
    raise ValueError(f"unknown control shape '{kind}'")


def shape_object(kind):
    """The wire object for a shape kind, made once in the hidden collection "autorig_shapes"."""
    name = "autorig_shape_" + kind
    obj = bpy.data.objects.get(name)
    if obj is not None and obj.type == 'MESH':
        return obj
    collection = bpy.data.collections.get(SHAPES_COLLECTION)
    if collection is None:
        collection = bpy.data.collections.new(SHAPES_COLLECTION)
        collection.hide_viewport = True
        collection.hide_render = True
    if collection.name not in bpy.context.scene.collection.children:
        bpy.context.scene.collection.children.link(collection)
    points, edges = shape_lines(kind)
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(points, edges, [])
    obj = bpy.data.objects.new(name, mesh)
    collection.objects.link(obj)
    return obj


def load_skeleton(path, guides_path=None, module_dir=None):
    """A skeleton dict: a skeleton file as it is, a template (+ guides) built by the autorig module."""
    path = bpy.path.abspath(path)
    with open(path, encoding="utf-8") as f:
        data = json.load(f)
    if isinstance(data, dict) and data.get("format") == "autorig-skeleton":
        return data
    autorig = import_autorig(module_dir)
    rig = autorig.load_rig(path, bpy.path.abspath(guides_path) if guides_path else "")
    return rig.skeleton()


def _same_frame(a, b, size, rotation=True, location=True):
    """Whether two edit bones have the same rest frame (head, and axes)."""
    if location and (a.head - b.head).length > 1e-6 * size:
        return False
    if rotation:
        qa, qb = a.matrix.to_quaternion(), b.matrix.to_quaternion()
        return abs(qa.dot(qb)) > 1.0 - 1e-9
    return True


def _short_name(name):
    """A bone name within Blender's limit (a hash keeps long names apart)."""
    if len(name.encode("utf-8")) <= MAX_NAME_BYTES:
        return name
    return name[:MAX_NAME_BYTES - 9] + "~" + format(zlib.crc32(name.encode("utf-8")), "08x")


def _layers(index):
    return [i == index for i in range(32)]


class _RigBuilder:
    """Edit-mode part of build_rig: control bones, helper bones, and the list of constraints to add."""

    def __init__(self, arm, skeleton, space, names, size):
        self.arm, self.skeleton, self.space, self.names, self.size = arm, skeleton, space, names, size
        self.edit = arm.data.edit_bones
        self.joints = {j["id"]: j for j in skeleton["joints"]}
        self.controls = {c["name"]: c for c in skeleton.get("controls", [])}
        self.helpers = set()
        self.jobs = []  # (owner bone, constraint kind, settings) for pose mode

    def bone_of(self, ref):
        """The bone of {"control": C} or {"joint": J}."""
        if "control" in ref:
            return self.edit[ref["control"]]
        return self.edit[self.names[ref["joint"]]]

    def frame_joint(self, c):
        """A joint whose rest frame the control shares (its own joint, else one it moves)."""
        candidates = [c.get("joint")] + [j for k in c.get("constraints", []) if k["kind"] in ("fk", "orient")
                                         for j in k["joints"]]
        q = Quaternion([c["orientation"][3]] + list(c["orientation"][:3]))
        for joint in candidates:
            if joint is None or self.names.get(joint) not in self.edit:
                continue
            j = self.joints[joint]
            qj = Quaternion([j["orientation"][3]] + list(j["orientation"][:3]))
            close = (Vector(j["position"]) - Vector(c["position"])).length < 1e-6 * self.size
            if close and abs(q.dot(qj)) > 1.0 - 1e-6:
                return self.edit[self.names[joint]]
        return None

    def add_control(self, c):
        check_names([c["name"]])
        if c["name"] in self.edit:
            raise ValueError(f"control '{c['name']}' has the name of a bone already in the rig")
        bone = self.edit.new(c["name"])
        length = max(float(c.get("size") or 0.0), 1e-3 * self.size)
        bone.head = self.space.point(c["position"])
        twin = self.frame_joint(c)
        if twin is not None:
            # On a joint: the deform bone's own frame (direction and roll), so that copying it is exact.
            bone.tail = bone.head + (twin.tail - twin.head).normalized() * length
            bone.roll = twin.roll
        else:
            # As build_armature orients a joint: Y along the aim axis, Z toward the up axis.
            bone.tail = bone.head + self.space.axis(c["orientation"], self.space.aim_local).normalized() * length
            up = self.space.axis(c["orientation"], self.space.up_local)
            if up.cross(bone.tail - bone.head).length > 1e-6:
                bone.align_roll(up)
        bone.use_deform = False
        bone.layers = _layers(CONTROL_LAYER)
        return bone

    def helper(self, name, frame, parent):
        """A hidden bone with `frame`'s rest frame, parented to `parent`: a constraint target that
        moves with `parent` but sits where the owner does, so that nothing jumps at rest."""
        bone = self.edit.new(_short_name(name))
        bone.head, bone.tail, bone.roll = frame.head.copy(), frame.tail.copy(), frame.roll
        bone.parent = parent
        bone.use_deform = False
        bone.hide = True
        bone.layers = _layers(HELPER_LAYER)
        self.helpers.add(bone.name)
        return bone

    def target_for(self, owner, target, rotation=True, location=True):
        """`target` itself when its rest frame is the owner's, else a helper under it."""
        if _same_frame(owner, target, self.size, rotation, location):
            return target.name
        return self.helper(f"{target.name}>{owner.name}", owner, target).name

    def build(self):
        controls = self.skeleton.get("controls", [])
        for c in controls:
            self.add_control(c)
        for c in controls:
            bone = self.edit[c["name"]]
            if c.get("parent"):
                bone.parent = self.bone_of(c["parent"])
            for k in c.get("constraints", []):
                self.plan_constraint(c, bone, k)
        for d in self.skeleton.get("drivers", []) or []:
            owner, source = self.edit[self.names[d["joint"]]], self.edit[self.names[d["source"]]]
            self.jobs.append((owner.name, d["kind"], {"target": source.name, "influence": float(d["weight"])}))

    def plan_constraint(self, c, bone, k):
        weight = k.get("weight")
        kind = k["kind"]
        if kind == "fk":
            for joint in k["joints"]:
                owner = self.edit[self.names[joint]]
                self.jobs.append((owner.name, "fk", {"target": self.target_for(owner, bone), "weight": weight}))
        elif kind == "orient" and k["joints"]:
            for joint in k["joints"]:
                owner = self.edit[self.names[joint]]
                target = self.target_for(owner, bone, location=False)
                self.jobs.append((owner.name, "orient", {"target": target, "weight": weight}))
        elif kind == "orient":
            # The control itself follows the target's turn: through a parent-space bone between the
            # control and its parent, so that the control's own rotation still adds on top.
            space = self.helper(c["name"] + ".space", bone, bone.parent)
            bone.parent = space
            target = self.target_for(space, self.bone_of(k["target"]), location=False)
            self.jobs.append((space.name, "orient", {"target": target, "weight": weight}))
        elif kind == "ik":
            chain = [self.edit[self.names[j]] for j in k["joints"]]
            tip = self.joints[k["tip"]]
            tip_point = self.space.point(tip["position"])
            last = chain[-1]
            # The IK target sits on the tip at rest (a helper under the control when the control does not).
            target = bone.name
            if (bone.head - tip_point).length > 1e-6 * self.size:
                target = self.helper(f"{bone.name}>{k['tip']}", self.edit[self.names[k["tip"]]], bone).name
            settings = {"target": target, "weight": weight, "chain_count": len(chain), "pole": None}
            if k.get("pole"):
                pole = self.edit[k["pole"]]
                settings["pole"] = pole.name
                settings["pole_angle"] = pole_angle(chain[0], last.tail, pole.head)
            self.jobs.append((last.name, "ik", settings))
        else:
            raise ValueError(f"control '{c['name']}': unknown constraint kind '{kind}'")


def pole_angle(base, tip_point, pole_point):
    """The IK pole angle that leaves a chain at rest where it is. Blender's solver turns the chain
    about the axis base head -> target so that the first bone's X axis turned by the pole angle
    toward its Z axis (x cos a + z sin a), seen square to that axis, points to the pole. So a is the
    angle for which that direction already points to the pole at rest."""
    axis = (tip_point - base.head).normalized()

    def across(v):  # v square to the axis
        return v - axis * v.dot(axis)

    to_pole = across(pole_point - base.head)
    if to_pole.length < 1e-12:
        return 0.0
    e1 = to_pole.normalized()
    e2 = axis.cross(e1)
    x, z = across(base.x_axis), across(base.z_axis)
    # (x cos a + z sin a) . e2 = 0, with a positive part along e1
    a = math.atan2(-x.dot(e2), z.dot(e2))
    if (x * math.cos(a) + z * math.sin(a)).dot(e1) < 0:
        a += math.pi
    return math.atan2(math.sin(a), math.cos(a))


def _drive_influence(constraint, arm, weight):
    """The constraint's influence from a custom property: value (on=1) or 1 - value (on=0)."""
    fcurve = constraint.driver_add("influence")
    driver = fcurve.driver
    driver.type = 'SCRIPTED'
    var = driver.variables.new()
    var.name = "switch"
    var.type = 'SINGLE_PROP'
    var.targets[0].id_type = 'OBJECT'
    var.targets[0].id = arm
    var.targets[0].data_path = f'pose.bones["{weight["control"]}"]["{weight["attribute"]}"]'
    driver.expression = "switch" if int(weight.get("on", 1)) else "1 - switch"
    for modifier in list(fcurve.modifiers):  # driver_add gives a Generator modifier: keep the raw value
        fcurve.modifiers.remove(modifier)


def _add_constraint(arm, owner, kind, settings):
    pose_bone = arm.pose.bones[owner]
    if kind == "fk":
        con = pose_bone.constraints.new('COPY_TRANSFORMS')
    elif kind in ("orient", "twist") and "weight" in settings:
        con = pose_bone.constraints.new('COPY_ROTATION')  # world space: takes the target's turn
    elif kind == "twist":
        # A twist joint: its share of the source's roll about its bone (Y), the twist of a
        # swing-twist split of the source's local turn, mapped at full influence. (A Copy Rotation
        # at partial influence blends rotations only approximately and scales the bone a little,
        # which a rigid piece on it would show.)
        con = pose_bone.constraints.new('TRANSFORM')
        con.owner_space = con.target_space = 'LOCAL'
        con.map_from = con.map_to = 'ROTATION'
        con.from_rotation_mode = 'SWING_TWIST_Y'
        con.map_to_x_from, con.map_to_y_from, con.map_to_z_from = 'X', 'Y', 'Z'
        con.from_min_y_rot, con.from_max_y_rot = -math.pi, math.pi
        w = settings["influence"]
        con.to_min_y_rot, con.to_max_y_rot = -w * math.pi, w * math.pi
        con.mix_mode_rot = 'ADD'
    elif kind == "orient":
        # A driver joint: a share of the source's local turn.
        con = pose_bone.constraints.new('COPY_ROTATION')
        con.owner_space = con.target_space = 'LOCAL'
        con.mix_mode = 'ADD'
        con.influence = settings["influence"]
    elif kind == "ik":
        con = pose_bone.constraints.new('IK')
        con.chain_count = settings["chain_count"]
        if settings["pole"]:
            con.pole_target = arm
            con.pole_subtarget = settings["pole"]
            con.pole_angle = settings["pole_angle"]
    else:
        raise ValueError(kind)
    con.name = "autorig " + kind
    con.target = arm
    con.subtarget = settings["target"]
    if settings.get("weight"):
        _drive_influence(con, arm, settings["weight"])
    return con


def _bone_group(arm, colour):
    """The bone group of one colour (made once per colour)."""
    rgb = [min(max(float(x), 0.0), 1.0) for x in colour]
    name = "autorig_" + "".join(format(round(x * 255), "02x") for x in rgb)
    group = arm.pose.bone_groups.get(name)
    if group is None:
        group = arm.pose.bone_groups.new(name=name)
        group.color_set = 'CUSTOM'
        group.colors.normal = rgb
        group.colors.select = [x + (1.0 - x) * 0.5 for x in rgb]
        group.colors.active = [x + (1.0 - x) * 0.8 for x in rgb]
    return group


def build_rig(skeleton_or_template_path, guides_path=None, y_up=True, module_dir=None, bone_names="autorig"):
    """A new armature object with autorig's control rig: the deform bones (as build_armature makes
    them) and one bone per control (named after it, its custom shape and colour, its attributes as
    custom properties), the controls' constraints (fk: Copy Transforms; ik: an IK constraint with a
    pole; orient: Copy Rotation; an IK/FK switch drives their influence) and the skeleton's drivers
    (twist / orient: a share of a joint's local turn). The input is a skeleton file, or a template
    (+ guides) the autorig module builds. `bone_names`: "autorig" (joint ids) or "blender" (.L/.R)
    for the deform bones; the controls keep their names. Nothing moves at rest."""
    if bone_names not in ("blender", "autorig"):
        raise ValueError(f"bone_names is '{bone_names}': expected 'blender' or 'autorig'")
    skeleton = load_skeleton(skeleton_or_template_path, guides_path, module_dir)
    return build_rig_from_skeleton(skeleton, y_up=y_up, bone_names=bone_names,
                                   template=bpy.path.abspath(skeleton_or_template_path))


def build_rig_from_skeleton(skeleton, y_up=True, bone_names="autorig", template=""):
    """build_rig for a skeleton dict already loaded."""
    names = blender_bone_names(skeleton) if bone_names == "blender" else {j["id"]: j["id"] for j in skeleton["joints"]}
    arm = build_armature(skeleton, None, y_up, names, template=template, mirror_rolls=bone_names == "blender")
    space = SkeletonSpace(arm, skeleton, y_up)
    heads = [space.point(j["position"]) for j in skeleton["joints"]]
    size = max((max(h) - min(h) for h in zip(*[tuple(v) for v in heads])), default=1.0) or 1.0

    view_layer = bpy.context.view_layer
    previous_active = view_layer.objects.active
    view_layer.objects.active = arm
    bpy.ops.object.mode_set(mode='EDIT')
    try:
        for bone in arm.data.edit_bones:
            bone.layers = _layers(DEFORM_LAYER)
        builder = _RigBuilder(arm, skeleton, space, names, size)
        builder.build()
    finally:
        bpy.ops.object.mode_set(mode='OBJECT')
        view_layer.objects.active = previous_active
    arm.data.layers = [i in (CONTROL_LAYER, DEFORM_LAYER) for i in range(32)]

    # Pose mode data: shapes, colours, attributes, then the constraints (their drivers read the attributes).
    for c in skeleton.get("controls", []):
        pose_bone = arm.pose.bones[c["name"]]
        pose_bone.custom_shape = shape_object(c.get("shape", "circle"))
        pose_bone.bone_group = _bone_group(arm, c.get("colour", (1.0, 1.0, 0.0)))
        for a in c.get("attributes", []):
            pose_bone[a["name"]] = float(a["value"])
            ui = pose_bone.id_properties_ui(a["name"])
            ui.update(min=float(a.get("min", 0.0)), max=float(a.get("max", 1.0)), soft_min=float(a.get("min", 0.0)),
                      soft_max=float(a.get("max", 1.0)), default=float(a["value"]), description=a.get("help", ""))
            pose_bone.property_overridable_library_set(f'["{a["name"]}"]', True)
    for owner, kind, settings in builder.jobs:
        _add_constraint(arm, owner, kind, settings)
    arm.data.display_type = 'WIRE'
    # The description stays with the rig, for switch_ik_fk (constraints name joints by id).
    arm[CONTROLS_PROPERTY] = json.dumps(skeleton.get("controls", []))
    arm[BONE_NAMES_PROPERTY] = json.dumps(names)
    arm.update_tag()
    view_layer.update()
    return arm


# ---- IK/FK switch that matches the side switched to onto the current pose

CONTROLS_PROPERTY = "autorig_controls"  # on a control rig: the skeleton's "controls" section (JSON)
BONE_NAMES_PROPERTY = "autorig_bone_names"  # on a control rig: joint id -> deform bone name (JSON)


@functools.lru_cache(maxsize=8)
def _parsed_controls(controls_text, names_text):
    """The stored description, and control name -> the settings control and attribute that switch
    its limb (for the settings control itself, the limb's FK and IK controls and its pole)."""
    controls = json.loads(controls_text)
    switch_of = {}
    for c in controls:
        for k in c.get("constraints", []):
            w = k.get("weight")
            if k["kind"] in ("fk", "ik") and w:
                pair = (w["control"], w["attribute"])
                for name in (c["name"], w["control"], k.get("pole")):
                    if name:
                        switch_of.setdefault(name, pair)
    return controls, json.loads(names_text), switch_of


def rig_description(armature_object):
    """What build_rig stored on a control rig: (controls, joint id -> bone name, control -> its
    limb's (settings control, attribute)). Raises ValueError on an armature build_rig did not make."""
    text = armature_object.get(CONTROLS_PROPERTY) if armature_object is not None else None
    if not isinstance(text, str):
        raise ValueError(f"'{getattr(armature_object, 'name', None)}' is not an autorig control rig "
                         "(build it with build_rig)")
    return _parsed_controls(text, armature_object.get(BONE_NAMES_PROPERTY, "{}"))


def _update(arm):
    arm.update_tag()  # a custom property set from Python does not tag the depsgraph itself
    bpy.context.view_layer.update()


def _across(v, axis):
    """The part of v square to axis."""
    a = axis.normalized()
    return v - a * v.dot(a)


def switch_ik_fk(armature_object, settings_control_name, value):
    """Set a limb's IK/FK switch to `value` (0 FK, 1 IK) without a jump: the side switched to is
    first matched onto the deform chain's current pose. To IK: Blender's IK solver starts from the
    chain bones' own channels (their pose before constraints), so these are set to the current pose,
    which already reaches the target; the IK control takes the tip joint's current frame (the tip
    takes its rotation); the pole goes where the solver's pole direction (the first bone's X axis
    turned by the pole angle toward its Z axis) already points, seen along the line first joint ->
    tip, so that the solver turns nothing. Each bone of the chain then keeps its frame, also a chain
    of three bones bent out of one plane. To FK, each FK control, from the top of the chain down,
    turns so that its joint keeps its current rotation (its location and scale are kept); the FK
    Copy Transforms override the chain's channels. Works in armature space on the evaluated pose.
    Returns the names of the controls it moved (the chain's deform bones are not listed)."""
    arm = armature_object
    controls, names, _ = rig_description(arm)
    value = float(value)
    if value not in (0.0, 1.0):
        raise ValueError(f"switch_ik_fk: value {value}, expected 0 (FK) or 1 (IK)")

    def switched(k):
        return k["kind"] in ("fk", "ik") and (k.get("weight") or {}).get("control") == settings_control_name

    iks = [(c, k) for c in controls for k in c.get("constraints", []) if switched(k) and k["kind"] == "ik"]
    fks = [(c, j) for c in controls for k in c.get("constraints", []) if switched(k) and k["kind"] == "fk"
           for j in k["joints"]]
    if not iks and not fks:
        raise ValueError(f"'{settings_control_name}' switches no IK/FK limb of '{arm.name}'")
    attribute = next(k["weight"]["attribute"] for c in controls for k in c.get("constraints", []) if switched(k))
    pose, rest = arm.pose.bones, arm.data.bones

    def bone(joint):
        return names.get(joint, joint)

    # What is kept: the deform bones as they are now, read before any control moves (at a blend
    # between IK and FK, moving a control would move them).
    _update(arm)
    joints = {bone(j) for c, k in iks for j in k["joints"] + [k["tip"]]} | {bone(j) for c, j in fks}
    kept = {j: pose[j].matrix.copy() for j in joints}
    moved = []

    if value == 1.0:
        for c, k in iks:
            # The solver's start: the chain's channels at the kept pose (all read before any is set).
            chain = [bone(j) for j in k["joints"]]
            basis = {j: arm.convert_space(pose_bone=pose[j], matrix=kept[j], from_space='POSE', to_space='LOCAL')
                     for j in chain}
            for j in chain:
                pose[j].matrix_basis = basis[j]
            # The IK target and the tip's orient target sit at the tip's rest frame under the control.
            tip = bone(k["tip"])
            pose[c["name"]].matrix = kept[tip] @ rest[tip].matrix_local.inverted() @ rest[c["name"]].matrix_local
            moved.append(c["name"])
            if k.get("pole") and len(k["joints"]) >= 2:
                _place_pole(arm, k, kept, bone)
                moved.append(k["pole"])
            _update(arm)
    else:
        # From the top of the chain down: a control's new matrix needs its parent's, updated.
        for c, joint in sorted(fks, key=lambda cj: len(pose[cj[0]["name"]].parent_recursive)):
            pb, j = pose[c["name"]], bone(joint)
            location, scale = pb.location.copy(), pb.scale.copy()
            pb.matrix = kept[j] @ rest[j].matrix_local.inverted() @ rest[c["name"]].matrix_local
            pb.location, pb.scale = location, scale  # a turn only
            moved.append(c["name"])
            _update(arm)

    pose[settings_control_name][attribute] = value
    _update(arm)
    return list(dict.fromkeys(moved))


def _place_pole(arm, k, kept, bone):
    """Put the pole where the IK solver, started from the kept pose, turns the chain nothing. Before
    solving, the solver turns the chain about the line first joint -> target until the first bone's
    X axis turned by the pole angle toward its Z axis (x cos a + z sin a), seen square to that line,
    points to the pole. The pole goes that way from the line, by the bend joint's distance from it
    plus the pole's rest distance from the bend joint."""
    pose, rest = arm.pose.bones, arm.data.bones
    first, bend, tip = bone(k["joints"][0]), bone(k["joints"][1]), bone(k["tip"])
    a, b, t = (kept[n].translation for n in (first, bend, tip))
    pole_rest = rest[k["pole"]].head_local
    gap = (pole_rest - rest[bend].head_local).length
    bend_out = _across(b - a, t - a)
    con = next((x for x in pose[bone(k["joints"][-1])].constraints
                if x.type == 'IK' and x.pole_subtarget == k["pole"]), None)
    out = Vector()
    if con is not None:
        x, z = kept[first].col[0].xyz, kept[first].col[2].xyz
        out = _across(x * math.cos(con.pole_angle) + z * math.sin(con.pole_angle), t - a)
    if out.length > 1e-6:
        point = b - bend_out + out.normalized() * (bend_out.length + gap)
    else:  # that direction along the line (or no pole constraint): the side the chain bends to
        out = bend_out
        if out.length < 1e-6 * (t - a).length:  # a straight chain: the rest side, turned with the first joint
            turn = (kept[first] @ rest[first].matrix_local.inverted()).to_3x3()
            out = turn @ (pole_rest - rest[bend].head_local)
        point = b + out.normalized() * gap
    m = pose[k["pole"]].matrix.copy()
    m.translation = point
    pose[k["pole"]].matrix = m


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


class OBJECT_OT_autorig_build_rig(bpy.types.Operator):
    """Build autorig's control rig (deform bones, controls, IK/FK switches) from the template and
    guides set in the panel (or from a skeleton file)"""
    bl_idname = "object.autorig_build_rig"
    bl_label = "autorig: Build Control Rig"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return context.mode == 'OBJECT' and bool(context.scene.autorig.template)

    def execute(self, context):
        s = context.scene.autorig
        try:
            arm = build_rig(s.template, s.guides or None, y_up=s.up_axis == 'Y', bone_names=s.bone_names.lower())
        except AutorigMissing as e:
            self.report({'ERROR'}, str(e))
            return {'CANCELLED'}
        except Exception as e:  # autorig.Error carries the CLI's message
            if type(e).__module__ == "autorig" or isinstance(e, (ValueError, OSError, KeyError)):
                self.report({'ERROR'}, str(e))
                return {'CANCELLED'}
            raise
        for o in context.view_layer.objects:
            o.select_set(False)
        arm.select_set(True)
        context.view_layer.objects.active = arm
        self.report({'INFO'}, f"autorig: control rig '{arm.name}' with {len(arm.data.bones)} bones")
        return {'FINISHED'}


def active_switch(context):
    """(armature, settings control, attribute) of the limb the active pose bone belongs to (its
    settings, FK, IK or pole control), else None."""
    arm = context.active_object
    if context.mode != 'POSE' or arm is None or arm.type != 'ARMATURE' or CONTROLS_PROPERTY not in arm:
        return None
    bone = arm.data.bones.active
    if bone is None:
        return None
    pair = rig_description(arm)[2].get(bone.name)
    return (arm,) + pair if pair else None


class POSE_OT_autorig_switch_ik_fk(bpy.types.Operator):
    """Switch the active control's limb between IK and FK, matching the side switched to onto the
    current pose so that the limb does not jump"""
    bl_idname = "pose.autorig_switch_ik_fk"
    bl_label = "autorig: Switch IK/FK"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return active_switch(context) is not None

    def execute(self, context):
        arm, settings, attribute = active_switch(context)
        value = 0 if arm.pose.bones[settings].get(attribute, 0.0) >= 0.5 else 1
        switch_ik_fk(arm, settings, value)
        self.report({'INFO'}, f"autorig: {settings} switched to {'IK' if value else 'FK'}")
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
        if s.source == 'TEMPLATE':
            layout.operator(OBJECT_OT_autorig_build_rig.bl_idname)
        if context.mode == 'POSE':
            layout.separator()
            layout.operator(POSE_OT_autorig_switch_ik_fk.bl_idname)


class AutorigPreferences(bpy.types.AddonPreferences):
    bl_idname = ADDON_NAME
    module_dir: StringProperty(name="autorig module folder", subtype='DIR_PATH',
                               description="Folder holding autorig.cpython-311-*.so (e.g. build/bridges/python)")

    def draw(self, context):
        self.layout.prop(self, "module_dir")


def menu_entry(self, context):
    self.layout.operator(OBJECT_OT_autorig_skin.bl_idname)


classes = (AutorigSettings, OBJECT_OT_autorig_skin, OBJECT_OT_autorig_build_rig, POSE_OT_autorig_switch_ik_fk,
           VIEW3D_PT_autorig, AutorigPreferences)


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
