"""The Blender add-on, run headless by CTest:

    blender -b --factory-startup --python-exit-code 1 --python test_blender_addon.py -- \
        --addon-dir bridges/blender --module-dir build/bridges/python --source-dir . \
        --example-dir build/tests/bridges/example --shared-dir ../shared --out-dir DIR --case CASE

Cases:
  template  the example creature (or a mesh the test makes) with configs/brachur.json: the add-on
            builds the armature; bones = skeleton, groups = autorig's weights, rigid shells under a pose;
  armature  a mesh parented to an existing armature (rest-pose bones -> joints), once for the armature
            the template case made (compared with autorig run on the same joints) and once for each
            shared .glb model imported with Blender's glTF importer (compared with autorig's re-skin of
            the file, vertices matched by position, where Blender's rest pose is the file's bind pose
            and the mesh is one of the file's skinned meshes);
  gltf      a .glb written by autorig, imported with Blender's own glTF importer: joints and weights
            arrive intact (vertices matched by position, since the importer may split or merge);
  obj_import  a Y-up OBJ of separate boxes through Blender's OBJ importers (which turn the object, not
            its vertices): the armature sits on the mesh, every box on autorig's bone for it;
  rerun     the operator run again replaces its armature, modifier and vertex groups;
  overrides an override that matches no shell is an operator warning and in the result;
  mirror    .L/.R bone names: left bones flip to mirrored right twins, Paste Flipped mirrors a pose,
            end markers are their parents' tails;
  gltf_numpy  a .glb imported through the add-on with Debian's numpy (which lacks numpy.bool).
Exits 0 when every check holds, 1 otherwise (sys.exit, and --python-exit-code for an uncaught error)."""

import argparse
import json
import math
import os
import sys
import tempfile
import traceback

import bpy
import numpy
from mathutils import Matrix, Quaternion, Vector

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
parser = argparse.ArgumentParser()
parser.add_argument("--addon-dir", required=True)
parser.add_argument("--module-dir", required=True)
parser.add_argument("--source-dir", required=True)
parser.add_argument("--example-dir", default="")
parser.add_argument("--shared-dir", default="")
parser.add_argument("--out-dir", default="")
CASES = ["template", "armature", "smooth", "gltf", "obj_import", "rerun", "overrides", "mirror", "gltf_numpy"]
parser.add_argument("--case", required=True, choices=CASES)
ARGS = parser.parse_args(argv)
sys.dont_write_bytecode = True  # no __pycache__ beside the add-on in the source tree
# Whether numpy has numpy.bool of its own (Debian's 1.24 has not), before the add-on may patch it.
NUMPY_HAS_BOOL = "bool" in numpy.__dict__

# The add-on as a user installs it: enabled through addon_utils, the module found through its preference.
sys.path.insert(0, ARGS.addon_dir)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import addon_utils  # noqa: E402
from blender_test_support import evaluated_world_positions, make_mesh_object, read_obj  # noqa: E402

addon_utils.enable("autorig_blender", default_set=True, handle_error=None)
import autorig_blender  # noqa: E402

bpy.context.preferences.addons["autorig_blender"].preferences.module_dir = ARGS.module_dir
autorig = autorig_blender.import_autorig()
assert os.path.dirname(autorig.__file__) == os.path.abspath(ARGS.module_dir), autorig.__file__

BRACHUR = os.path.join(ARGS.source_dir, "configs", "brachur.json")
BRACHUR_GUIDES = os.path.join(ARGS.source_dir, "configs", "brachur.guides.json")
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)
    return condition


def report(message):
    print("autorig blender test:", message)


def reset_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("autorig_blender", default_set=True, handle_error=None)
    bpy.context.preferences.addons["autorig_blender"].preferences.module_dir = ARGS.module_dir


def example_mesh():
    path = os.path.join(ARGS.example_dir, "brachur_mesh.obj") if ARGS.example_dir else ""
    if not os.path.isfile(path):
        raise SystemExit("the example creature is missing (run make_example): " + path)
    return path, *read_obj(path)


def select_only(obj):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def groups_per_vertex(mesh_object, bone_names):
    """Per vertex, the sorted (bone name, weight) pairs of its groups named after bones."""
    names = {g.index: g.name for g in mesh_object.vertex_groups}
    out = []
    for v in mesh_object.data.vertices:
        out.append(sorted((names[g.group], g.weight) for g in v.groups if names[g.group] in bone_names and g.weight > 0))
    return out


def expected_per_vertex(result, joint_names):
    return [sorted((joint_names[j], w) for j, w in influences) for influences in result.vertex_weights()]


def compare_groups(mesh_object, result, joint_names, label):
    actual = groups_per_vertex(mesh_object, set(joint_names))
    expected = expected_per_vertex(result, joint_names)
    check(len(actual) == len(expected) == result.vertex_count,
          f"{label}: {len(actual)} Blender vertices, {result.vertex_count} weighted by autorig")
    bad = 0
    for v, (a, e) in enumerate(zip(actual, expected)):
        same = [n for n, _ in a] == [n for n, _ in e] and all(abs(x - y) < 1e-6 for (_, x), (_, y) in zip(a, e))
        if not same:
            if bad < 5:
                print(f"  vertex {v}: groups {a}, autorig {e}")
            bad += 1
    check(bad == 0, f"{label}: {bad} vertices whose groups differ from autorig's weights")
    report(f"{label}: {len(actual)} vertices, every vertex's groups equal autorig's weights" if bad == 0 else
           f"{label}: {bad} vertices differ")


def shell_pairs(members, rng, limit=400):
    """Vertex pairs inside a shell: all of them for a small shell, else a random sample."""
    k = len(members)
    if k * (k - 1) // 2 <= limit:
        i, j = numpy.triu_indices(k, 1)
    else:
        i = rng.integers(0, k, limit)
        j = rng.integers(0, k, limit)
    return members[i], members[j]


def check_rigid_under_pose(mesh_object, armature_object, result, joint_names, label, joints_to_turn):
    """Turns each joint's pose bone; every shell keeps its inner distances, and the joint's own shells move."""
    shells = result.shells
    joint_of_shell = list(result.shell_joints)
    rest = evaluated_world_positions(mesh_object)
    size = float(numpy.linalg.norm(rest.max(axis=0) - rest.min(axis=0)))
    rng = numpy.random.default_rng(7)
    pairs = [shell_pairs(numpy.asarray(shells.members(s), dtype=numpy.int64), rng) for s in range(len(shells))]
    worst_change, turned, moved_shells = 0.0, 0, 0
    for name in joints_to_turn:
        pose_bone = armature_object.pose.bones[name]
        saved = pose_bone.rotation_mode, pose_bone.rotation_quaternion.copy(), pose_bone.rotation_euler.copy()
        pose_bone.rotation_mode = 'QUATERNION'
        pose_bone.rotation_quaternion = (pose_bone.rotation_quaternion @
                                         Quaternion(Vector((0.3, 1.0, 0.2)).normalized(), math.radians(40)))
        posed = evaluated_world_positions(mesh_object)
        for s, (a, b) in enumerate(pairs):
            if len(a) == 0:
                continue
            before = numpy.linalg.norm(rest[a] - rest[b], axis=1)
            after = numpy.linalg.norm(posed[a] - posed[b], axis=1)
            worst_change = max(worst_change, float(numpy.abs(after - before).max()))
        own = [s for s in range(len(shells)) if joint_names[joint_of_shell[s]] == name]
        for s in own:
            members = numpy.asarray(shells.members(s), dtype=numpy.int64)
            moved = float(numpy.linalg.norm(posed[members] - rest[members], axis=1).max())
            if check(moved > 1e-4 * size, f"{label}: shell {s} of {name} did not move when {name} turned ({moved})"):
                moved_shells += 1
        pose_bone.rotation_mode, pose_bone.rotation_quaternion, pose_bone.rotation_euler = saved
        turned += 1
    back = evaluated_world_positions(mesh_object)
    check(float(numpy.abs(back - rest).max()) < 1e-5 * size, f"{label}: the rest pose does not come back")
    check(worst_change < 1e-5 * size,
          f"{label}: a shell's inner distance changed by {worst_change} (model size {size})")
    report(f"{label}: turned {turned} joints by 40 degrees; {len(shells)} shells, largest change of an inner "
           f"distance {worst_change:.3g} (model size {size:.4g}); {moved_shells} shells of the turned joints moved")
    return worst_change


def joints_with_shells(result, joint_names, count):
    used = sorted(set(int(j) for j in result.shell_joints))
    step = max(1, len(used) // count)
    return [joint_names[j] for j in used[::step]][:count]


def end_markers(skeleton):
    """A template chain's end markers (finger_L_end, a leg's toe), by autorig's rule: a module's joint
    that nothing hangs from and that follows its chain's previous joint."""
    by_id = {j["id"]: j for j in skeleton["joints"]}
    parents = {j["parent"] for j in skeleton["joints"]}
    return {j["id"] for j in skeleton["joints"] if j["module"] and j["id"] not in parents and
            j["previous"] != j["id"] and by_id[j["previous"]]["next"] == j["id"]}


def expected_blender_names(skeleton):
    """The Blender names of the default naming's ids ({name}_{side}_{index}, sides L/R/C): the side
    label of a left or right joint becomes a .L/.R suffix, centre joints keep their ids."""
    out = {}
    for j in skeleton["joints"]:
        label = {"left": "L", "right": "R"}.get(j["side"])
        if label is None:
            out[j["id"]] = j["id"]
            continue
        parts = j["id"].split("_")
        parts.remove(label)
        out[j["id"]] = "_".join(parts) + "." + label
    return out


def check_bones_equal_skeleton(arm, skeleton, names, label, weighted=()):
    """The armature's bones are the skeleton's joints (by their Blender names) less the chain end
    markers that carry no weight (not in `weighted`), with the same parents and deform flags, heads (world space) at the joints turned to
    Z-up; each end marker is its parent's tail."""
    bones = arm.data.bones
    markers = end_markers(skeleton) - set(weighted)
    wanted = sorted(names[j["id"]] for j in skeleton["joints"] if j["id"] not in markers)
    check(sorted(b.name for b in bones) == wanted,
          f"{label}: bones {sorted(b.name for b in bones)[:8]}... differ from the joints {wanted[:8]}...")
    worst = 0.0
    by_id = {j["id"]: j for j in skeleton["joints"]}
    for j in skeleton["joints"]:
        x, y, z = j["position"]
        where = Vector((x, -z, y))
        if j["id"] in markers:
            parent = bones.get(names[j["parent"]])
            if check(parent is not None, f"{label}: no bone for {j['parent']}, the parent of {j['id']}"):
                worst = max(worst, (arm.matrix_world @ parent.tail_local - where).length)
            continue
        bone = bones.get(names[j["id"]])
        if not check(bone is not None, f"{label}: no bone {names[j['id']]} for {j['id']}"):
            continue
        parent = names[j["parent"]] if j["parent"] is not None else None
        check((bone.parent.name if bone.parent else None) == parent, f"{label}: bone {bone.name}: parent differs")
        worst = max(worst, (arm.matrix_world @ bone.head_local - where).length)
        check(bone.use_deform == j["deform"], f"{label}: bone {bone.name}: deform differs")
    check(worst < 1e-4, f"{label}: bone heads (or end tails) differ from the joint positions by up to {worst}")
    report(f"{label}: {len(bones)} bones for {len(by_id)} joints ({len(markers)} end markers as tails); names, "
           f"parents and heads equal the skeleton's (largest difference {worst:.2g})")


# ---- cases

def case_template():
    path, positions, faces = example_mesh()
    # Blender is Z-up: the Y-up creature turned to Z-up in world space, its vertices stored in an object
    # that is moved and turned (the add-on must read them through the object's world matrix).
    z_up = [[x, -z, y] for x, y, z in positions]
    placement = Matrix.Translation((0.5, -2.0, 1.0)) @ Matrix.Rotation(math.radians(30), 4, 'Z')
    local = autorig_blender.transform_points(placement.inverted(), numpy.array(z_up)).tolist()
    obj = make_mesh_object("creature", local, faces)
    obj.matrix_world = placement
    select_only(obj)
    bpy.context.scene.autorig.source = 'TEMPLATE'
    # A broken template: the operator refuses with autorig's message and changes nothing.
    bad = os.path.join(ARGS.source_dir, "tests", "data", "bad", "length_zero.json")
    bpy.context.scene.autorig.template = bad
    try:
        autorig.load_rig(bad)
        message = None
    except autorig.Error as e:
        message = str(e)
    try:
        outcome = bpy.ops.object.autorig_skin()
    except RuntimeError as e:  # an operator's error report, raised in background mode
        outcome = str(e)
    check(message is not None and message in str(outcome), f"broken template: the operator said {outcome!r}")
    check(obj.parent is None and len(obj.vertex_groups) == 0 and len(obj.modifiers) == 0 and
          not any(o.type == 'ARMATURE' for o in bpy.data.objects), "a failed run left something behind")
    report(f"broken template: the operator refused with autorig's message: {message}")
    bpy.context.scene.autorig.template = BRACHUR
    bpy.context.scene.autorig.guides = BRACHUR_GUIDES
    check(bpy.ops.object.autorig_skin() == {'FINISHED'}, "the operator did not finish")
    arm = obj.parent
    if not check(arm is not None and arm.type == 'ARMATURE', "the mesh is not parented to a new armature"):
        return
    check(numpy.allclose(numpy.array(arm.matrix_world), numpy.eye(4), atol=1e-6),
          "the armature is not at the origin of world space")
    check(numpy.allclose(numpy.array(obj.matrix_world), numpy.array(placement), atol=1e-5),
          "the mesh moved when it was parented to the armature")

    rig = autorig.load_rig(BRACHUR, BRACHUR_GUIDES)
    result = autorig.rigid_skin(positions, faces, rig)  # the Y-up file as the CLI reads it
    skeleton = result.skeleton()
    names = expected_blender_names(skeleton)
    bone_names = [names[n] for n in rig.joint_names]
    check_bones_equal_skeleton(arm, skeleton, names, "template")
    mods = [m for m in obj.modifiers if m.type == 'ARMATURE']
    check(len(mods) == 1 and mods[0].object == arm, "no Armature modifier on the new armature")
    compare_groups(obj, result, bone_names, "template")
    check_rigid_under_pose(obj, arm, result, bone_names, "template",
                           joints_with_shells(result, bone_names, 12))

    # The same armature as an existing one: a fresh copy of the mesh parented to it, skinned from its bones.
    copy = make_mesh_object("creature_copy", local, faces)
    copy.matrix_world = obj.matrix_world.copy()
    copy.parent = arm
    copy.matrix_parent_inverse = arm.matrix_world.inverted()
    copy.matrix_world = obj.matrix_world.copy()
    arm.matrix_world = Matrix.Translation((1.0, 2.0, 0.0)) @ arm.matrix_world  # moves both; spaces must still agree
    select_only(copy)
    bpy.context.scene.autorig.source = 'ARMATURE'
    bpy.context.scene.autorig.strategy = 'u_direction'  # the seed method this time, chosen in the UI's list
    check(bpy.ops.object.autorig_skin() == {'FINISHED'}, "the operator did not finish (armature)")
    bpy.context.scene.autorig.strategy = 'DEFAULT'
    check(bpy.data.texts["autorig_report.json"].as_string().find('"strategy": "u_direction"') >= 0,
          "the report text does not name the strategy chosen")
    names, parents, heads, orientations, deform = autorig_blender.armature_joints(arm)
    joints_rig = autorig.rig_from_joints(names, parents, heads, orientations, deform=deform)
    # In the armature's space the mesh is the template's Y-up creature turned to Z-up.
    expected = autorig.rigid_skin(numpy.array(z_up), faces, joints_rig, strategy="u_direction")
    compare_groups(copy, expected, joints_rig.joint_names, "existing armature (from the template), u_direction")
    check_rigid_under_pose(copy, arm, expected, joints_rig.joint_names, "existing armature (from the template)",
                           joints_with_shells(expected, joints_rig.joint_names, 6))

    # The creature in metres (the template is in centimetres): refused with the Mesh scale that fits,
    # which then skins it with the armature made in the mesh's units.
    metres = make_mesh_object("creature_in_metres", [[c / 100 for c in p] for p in z_up], faces)
    select_only(metres)
    settings = bpy.context.scene.autorig
    settings.source = 'TEMPLATE'
    try:
        outcome = bpy.ops.object.autorig_skin()
    except RuntimeError as e:
        outcome = str(e)
    check("times smaller than its rig" in str(outcome) and "mesh_scale=100" in str(outcome),
          f"a mesh in metres: the operator said {outcome!r}")
    check(metres.parent is None and len(metres.vertex_groups) == 0, "a refused run left something behind")
    settings.mesh_scale = 100
    check(bpy.ops.object.autorig_skin() == {'FINISHED'}, "the operator did not finish with Mesh scale 100")
    settings.mesh_scale = 0
    scaled = metres.parent
    if check(scaled is not None and scaled.type == 'ARMATURE', "the mesh in metres got no armature"):
        knee = next(j for j in skeleton["joints"] if j["id"] == "leg_L_knee")
        x, y, z = (c / 100 for c in knee["position"])
        head = scaled.data.bones[expected_blender_names(skeleton)["leg_L_knee"]].head_local
        check(numpy.allclose(tuple(head), (x, -z, y), atol=1e-5),
              f"the knee of the armature in metres is at {tuple(head)}, not {(x, -z, y)}")
        compare_groups(metres, result, bone_names, "template, mesh in metres")
        report("a mesh in metres: refused with mesh_scale=100, then skinned with Mesh scale 100")


def y_up_to_z_up(points):
    p = numpy.asarray(points, dtype=numpy.float64)
    return numpy.stack([p[:, 0], -p[:, 2], p[:, 1]], axis=1)


def rest_world_positions(mesh_object, world=True):
    """The mesh's own (undeformed) vertices in world space (or as stored, world=False)."""
    co = numpy.empty(len(mesh_object.data.vertices) * 3, dtype=numpy.float64)
    mesh_object.data.vertices.foreach_get("co", co)
    if not world:
        return co.reshape(-1, 3)
    m = numpy.array(mesh_object.matrix_world, dtype=numpy.float64)
    return co.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]


class ByPosition:
    """autorig's joint names by vertex position: which joints have a vertex within `eps` of a point."""

    def __init__(self, points, names, eps):
        from mathutils.kdtree import KDTree
        self.tree = KDTree(len(points))
        for i, p in enumerate(points):
            self.tree.insert(Vector(p), i)
        self.tree.balance()
        self.names, self.eps = names, eps

    def joints_at(self, point):
        return {self.names[i] for _, i, _ in self.tree.find_range(Vector(point), self.eps)}


def match_by_position(by_position, points, groups):
    """Compares each vertex's single group with autorig's joint(s) at its position. Returns counts:
    unique (one joint there) agreeing, unique disagreeing, shared position (several joints) where the
    group is one of them, shared where it is not, and vertices with no autorig vertex there."""
    counts = dict(agree=0, disagree=0, shared_agree=0, shared_disagree=0, nowhere=0)
    for p, g in zip(points, groups):
        joints = by_position.joints_at(p)
        name = g[0][0] if len(g) == 1 else None
        if not joints:
            counts["nowhere"] += 1
        elif len(joints) == 1:
            counts["agree" if name in joints else "disagree"] += 1
        else:
            counts["shared_agree" if name in joints else "shared_disagree"] += 1
    return counts


def case_armature_models():
    models = []
    folder = os.path.join(ARGS.shared_dir, "models") if ARGS.shared_dir else ""
    if not os.path.isdir(folder):
        report("no shared models: the imported-armature case on them is skipped")
        return
    models = sorted(os.path.join(folder, f) for f in os.listdir(folder) if f.endswith(".glb"))
    check(models, folder + " holds no .glb model")
    compared = 0
    for model in models:
        reset_scene()
        label = "imported " + os.path.basename(model)
        try:
            objects = autorig_blender.import_gltf(model)
        except Exception as e:  # the importer itself
            check(False, f"{label}: Blender's importer failed: {e}")
            continue
        meshes = [o for o in objects if o.type == 'MESH' and autorig_blender.parent_armature(o) is not None]
        if not check(meshes, f"{label}: no mesh parented to an armature"):
            continue
        gltf = autorig.read_skinned_gltf(model)
        # The rigid path: every vertex in one group (case_smooth checks the blended one).
        theirs = autorig.rigid_skin(gltf.mesh, gltf.rig, mode="rigid")
        # autorig's joint at every position of the file (in Blender's Z-up).
        file_points = y_up_to_z_up(gltf.mesh.positions)
        size = float(numpy.linalg.norm(file_points.max(axis=0) - file_points.min(axis=0)))
        by_position = ByPosition(file_points, [gltf.rig.joint_names[j] for j in theirs.vertex_joints], 1e-5 * size)
        totals = dict(agree=0, disagree=0, shared_agree=0, shared_disagree=0, nowhere=0)
        vertices = 0
        for obj in meshes:
            arm = autorig_blender.parent_armature(obj)
            for g in list(obj.vertex_groups):
                obj.vertex_groups.remove(g)  # the file's own weights are not kept
            select_only(obj)
            bpy.context.scene.autorig.source = 'ARMATURE'
            bpy.context.scene.autorig.mode = 'RIGID'
            if not check(bpy.ops.object.autorig_skin() == {'FINISHED'}, f"{label}: the operator did not finish"):
                continue
            names = [b.name for b in arm.data.bones]
            groups = groups_per_vertex(obj, set(names))
            check(all(len(g) == 1 and abs(g[0][1] - 1.0) < 1e-6 for g in groups),
                  f"{label}: a vertex is not in exactly one group at weight 1")
            vertices += len(groups)
            # Compare with autorig's re-skin of the file, by position: the importer keeps the vertices as
            # stored (the mesh's own coordinates) and places the object by its node; autorig reads the
            # vertices as stored too, so one of the two spaces matches.
            in_armature = autorig_blender.transform_points(arm.matrix_world.inverted() @ obj.matrix_world,
                                                            rest_world_positions(obj, world=False))
            heads = {b.name: b.head_local for b in arm.data.bones}
            offset = max((heads[n] - Vector(p)).length for n, p in
                         zip(gltf.rig.joint_names, y_up_to_z_up(gltf.rig.positions)) if n in heads)
            if offset > 1e-4 * size:
                report(f"{label} / {obj.name}: Blender's rest pose is not the file's bind pose (bone heads off by "
                       f"{offset:.3g}): not compared by position")
                continue
            counts = match_by_position(by_position, in_armature, groups)
            if counts["nowhere"] == len(groups):
                # e.g. RobotExpressive's unskinned meshes hung under bones, which the file's skin (and so
                # autorig's reading of it) does not hold.
                report(f"{label} / {obj.name}: no vertex lands on one of the file's skinned vertices: not "
                       "compared by position")
                continue
            for k, v in counts.items():
                totals[k] += v
            positions, faces, sizes = autorig_blender.mesh_arrays(obj.data)
            to_arm = arm.matrix_world.inverted() @ obj.matrix_world
            bn, bp, bh, bo, bd = autorig_blender.armature_joints(arm)
            expected = autorig.rigid_skin(autorig_blender.transform_points(to_arm, positions), faces,
                                          autorig.rig_from_joints(bn, bp, bh, bo, deform=bd), face_sizes=sizes,
                                          mode="rigid")
            compare_groups(obj, expected, expected.rig.joint_names, f"{label} / {obj.name}")
            check_rigid_under_pose(obj, arm, expected, expected.rig.joint_names, f"{label} / {obj.name}",
                                   joints_with_shells(expected, expected.rig.joint_names, 4))
        check(totals["disagree"] == 0 and totals["shared_disagree"] == 0 and totals["nowhere"] == 0,
              f"{label}: by position, against autorig's re-skin of the file: {totals}")
        compared += sum(totals.values())
        report(f"{label}: {vertices} vertices in {len(meshes)} meshes; by position against `autorig skin` on the "
               f"file: {totals}")


    check(compared > 0, "no imported model could be compared with autorig's re-skin by position")


def case_smooth():
    """An organic character (one connected skin) skinned through the operator in the default mode:
    its vertices get several groups each, exactly the module's blended weights."""
    model = os.path.join(ARGS.shared_dir, "models", "corpus", "organic", "q_deer.glb") if ARGS.shared_dir else ""
    if not os.path.isfile(model):
        report("no shared organic model: the smooth case is skipped")
        return
    reset_scene()
    objects = autorig_blender.import_gltf(model)
    meshes = [o for o in objects if o.type == 'MESH' and autorig_blender.parent_armature(o) is not None]
    if not check(meshes, "smooth: no mesh parented to an armature"):
        return
    for obj in meshes:
        arm = autorig_blender.parent_armature(obj)
        for g in list(obj.vertex_groups):
            obj.vertex_groups.remove(g)
        select_only(obj)
        bpy.context.scene.autorig.source = 'ARMATURE'
        bpy.context.scene.autorig.mode = 'AUTO'
        if not check(bpy.ops.object.autorig_skin() == {'FINISHED'}, "smooth: the operator did not finish"):
            continue
        positions, faces, sizes = autorig_blender.mesh_arrays(obj.data)
        to_arm = arm.matrix_world.inverted() @ obj.matrix_world
        bn, bp, bh, bo, bd = autorig_blender.armature_joints(arm)
        expected = autorig.rigid_skin(autorig_blender.transform_points(to_arm, positions), faces,
                                      autorig.rig_from_joints(bn, bp, bh, bo, deform=bd), face_sizes=sizes)
        check(expected.smooth_shells, "smooth: autorig gave the deer no smooth shell")
        compare_groups(obj, expected, expected.rig.joint_names, f"smooth / {obj.name}")
        groups = groups_per_vertex(obj, set(expected.rig.joint_names))
        blended = sum(len(g) > 1 for g in groups)
        check(blended > len(groups) // 2, f"smooth: only {blended} of {len(groups)} vertices in several groups")
        check(all(g and len(g) <= 4 and abs(sum(w for _, w in g) - 1) < 1e-5 for g in groups),
              "smooth: a vertex without groups, in more than 4, or whose weights do not sum to 1")
        report(f"smooth / {obj.name}: {len(groups)} vertices, {blended} in several groups, as autorig weighted them")


def case_gltf():
    path, positions, faces = example_mesh()
    rig = autorig.load_rig(BRACHUR, BRACHUR_GUIDES)
    result = autorig.rigid_skin(autorig.read_mesh(path), rig)
    with tempfile.TemporaryDirectory() as tmp:
        glb = os.path.join(tmp, "creature.glb")
        result.write_glb(glb)
        objects = autorig_blender.import_gltf(glb)
    arms = [o for o in objects if o.type == 'ARMATURE']
    meshes = [o for o in objects if o.type == 'MESH']
    if not check(len(arms) == 1 and meshes, f"import: {len(arms)} armatures, {len(meshes)} meshes"):
        return
    arm = arms[0]
    bones = arm.data.bones
    check(sorted(b.name for b in bones) == sorted(rig.joint_names),
          f"import: {len(bones)} bones, the skeleton has {len(rig)} joints")
    worst = 0.0
    skeleton = result.skeleton()
    for j in skeleton["joints"]:
        bone = bones.get(j["id"])
        if bone is None:
            continue
        check((bone.parent.name if bone.parent else None) == j["parent"], f"import: bone {j['id']}: parent differs")
        x, y, z = j["position"]
        head = arm.matrix_world @ bone.head_local
        worst = max(worst, (head - Vector((x, -z, y))).length)
    check(worst < 1e-3, f"import: bone heads off by {worst}")
    # Weights by position: autorig's joint at each (Z-up) position.
    points = y_up_to_z_up(numpy.asarray(positions, dtype=numpy.float32))
    size = float(numpy.linalg.norm(points.max(axis=0) - points.min(axis=0)))
    by_position = ByPosition(points, [rig.joint_names[j] for j in result.vertex_joints], 1e-5 * size)
    totals = dict(agree=0, disagree=0, shared_agree=0, shared_disagree=0, nowhere=0)
    imported = unweighted = 0
    names = set(rig.joint_names)
    for obj in meshes:
        groups = groups_per_vertex(obj, names)
        imported += len(groups)
        unweighted += sum(1 for g in groups if not g or abs(sum(w for _, w in g) - 1.0) > 1e-4)
        for k, v in match_by_position(by_position, rest_world_positions(obj), groups).items():
            totals[k] += v
    check(unweighted == 0, f"import: {unweighted} vertices without weights summing to 1")
    check(imported == len(positions), f"import: {imported} vertices imported, autorig wrote {len(positions)}")
    check(totals["disagree"] == 0 and totals["shared_disagree"] == 0 and totals["nowhere"] == 0,
          f"import: by position against autorig's weights: {totals}")
    report(f"glTF import: {len(bones)} bones (heads within {worst:.2g}), {imported} imported vertices "
           f"({len(positions)} in autorig's file); by position against autorig's weights: {totals}")


def out_dir():
    folder = ARGS.out_dir or tempfile.mkdtemp(prefix="autorig_blender_")
    os.makedirs(folder, exist_ok=True)
    return folder


def write_pieces_obj(path, rig):
    """A robot of separate boxes, Y-up as OBJ files are: one box along each bone of `rig` (from a
    deforming joint to the next joint of its chain). Returns the joint each box was made for."""
    skeleton = rig.skeleton()
    by_id = {j["id"]: j for j in skeleton["joints"]}
    lines, owners, count = ["# autorig Blender test: one box per bone, Y-up", "o robot"], [], 0
    for j in skeleton["joints"]:
        a = numpy.array(j["position"], dtype=numpy.float64)
        b = numpy.array(by_id[j["next"]]["position"], dtype=numpy.float64)
        length = float(numpy.linalg.norm(b - a))
        if not j["deform"] or j["next"] == j["id"] or length < 1e-3:
            continue
        d = (b - a) / length
        side = numpy.cross(d, [0.0, 0.0, 1.0] if abs(d[2]) < 0.9 else [1.0, 0.0, 0.0])
        side /= numpy.linalg.norm(side)
        third = numpy.cross(d, side)
        half = 0.12 * length
        for t in (0.25, 0.75):
            for u in (-half, half):
                for w in (-half, half):
                    p = a + t * (b - a) + u * side + w * third
                    lines.append("v {:.6f} {:.6f} {:.6f}".format(*p))
        base = 8 * count + 1
        for quad in ((0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)):
            lines.append("f " + " ".join(str(base + k) for k in quad))
        owners.append(j["id"])
        count += 1
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return owners


def obj_importers():
    """Blender's own OBJ importers in this version: (label, function(path))."""
    out = []
    # dir(), not hasattr(): bpy.ops gives a wrapper for any name, so hasattr() is always true.
    if "obj_import" in dir(bpy.ops.wm):
        out.append(("wm.obj_import", lambda path: bpy.ops.wm.obj_import(filepath=path)))
    if "obj" in dir(bpy.ops.import_scene):
        out.append(("import_scene.obj", lambda path: bpy.ops.import_scene.obj(filepath=path)))
    return out


def import_one_mesh(importer, path):
    before = set(bpy.data.objects)
    importer(path)
    made = [o for o in bpy.data.objects if o not in before and o.type == 'MESH']
    if len(made) != 1:
        raise RuntimeError(f"the importer made {len(made)} meshes from {path}")
    return made[0]


def run_operator(**settings):
    s = bpy.context.scene.autorig
    s.source = 'TEMPLATE'
    s.template, s.guides = BRACHUR, BRACHUR_GUIDES
    for key, value in settings.items():
        if check(hasattr(s, key), f"the add-on has no setting '{key}'"):
            setattr(s, key, value)
    return bpy.ops.object.autorig_skin()


def case_obj_import():
    """A Y-up multi-piece OBJ through Blender's own importers (which turn the object, not its
    vertices): the armature sits on the mesh and every piece is on the bone autorig gives it when it
    reads the file itself."""
    rig = autorig.load_rig(BRACHUR, BRACHUR_GUIDES)
    path = os.path.join(out_dir(), "robot_pieces.obj")
    owners = write_pieces_obj(path, rig)
    direct = autorig.rigid_skin(autorig.read_mesh(path), rig)  # as `autorig skin robot_pieces.obj` does
    skeleton = direct.skeleton()
    names = {n: n for n in rig.joint_names}  # bone names 'autorig': this case is about places
    file_points = y_up_to_z_up(direct.mesh.positions)
    size = float(numpy.linalg.norm(file_points.max(axis=0) - file_points.min(axis=0)))
    own_joint = sum(rig.joint_names[int(j)] == o for j, o in zip(direct.shell_joints, owners))
    report(f"{path}: {len(owners)} boxes; autorig on the file: {len(direct.shells)} shells, {own_joint} on the "
           f"joint they were made for, {len(direct.flagged)} flagged")
    check(len(direct.shells) == len(owners), f"autorig found {len(direct.shells)} shells in {len(owners)} boxes")
    importers = obj_importers()
    check(importers, "this Blender has no OBJ importer")
    for label, importer in importers:
        reset_scene()
        obj = import_one_mesh(importer, path)
        turned = not numpy.allclose(numpy.array(obj.matrix_world), numpy.eye(4), atol=1e-6)
        report(f"{label}: object matrix {'turned' if turned else 'identity'}: "
               f"{[[round(x, 3) for x in row] for row in obj.matrix_world]}")
        select_only(obj)
        if not check(run_operator(bone_names='AUTORIG') == {'FINISHED'}, f"{label}: the operator did not finish"):
            continue
        arm = obj.parent
        if not check(arm is not None and arm.type == 'ARMATURE', f"{label}: the mesh is not parented to an armature"):
            continue
        check_bones_equal_skeleton(arm, skeleton, names, f"OBJ via {label}")
        # The armature sits on the mesh: its bone heads' box against the mesh's box, in world space.
        mesh_world = rest_world_positions(obj)
        heads = numpy.array([tuple(arm.matrix_world @ b.head_local) for b in arm.data.bones])
        gap = float(numpy.linalg.norm((heads.min(axis=0) + heads.max(axis=0)) / 2 -
                                      (mesh_world.min(axis=0) + mesh_world.max(axis=0)) / 2))
        check(gap < 0.05 * size, f"{label}: the armature's centre is {gap:.3g} from the mesh's (size {size:.3g})")
        # Every piece on autorig's bone for it, by position (the importer keeps each box's corners).
        by_position = ByPosition(file_points, [names[rig.joint_names[j]] for j in direct.vertex_joints],
                                 1e-5 * size)
        groups = groups_per_vertex(obj, set(names.values()))
        counts = match_by_position(by_position, mesh_world, groups)
        check(counts["agree"] == len(groups) and len(groups) == len(file_points),
              f"{label}: by position against autorig on the file: {counts} of {len(groups)} vertices")
        result_text = bpy.data.texts["autorig_report.json"].as_string()
        flagged = result_text.count('"flagged": true')
        check(flagged == len(direct.flagged), f"{label}: {flagged} shells flagged, autorig on the file flags "
                                              f"{len(direct.flagged)}")
        used = {g.name for g in obj.vertex_groups}
        report(f"OBJ via {label}: armature centre {gap:.2g} from the mesh's (size {size:.3g}); {len(used)} vertex "
               f"groups; by position: {counts}; {flagged} flagged")


def case_rerun():
    """Running the add-on again on the same mesh replaces what it made: one armature (the same
    object, rebuilt), one Armature modifier, and only the last run's vertex groups; after the user
    deletes the armature, a rerun makes a new one and still one modifier."""
    path, positions, faces = example_mesh()
    obj = make_mesh_object("creature", [[x, -z, y] for x, y, z in positions], faces)
    keep = obj.vertex_groups.new(name="user_group")  # the user's own group survives every run
    select_only(obj)
    check(run_operator(bone_names='BLENDER') == {'FINISHED'}, "first run did not finish")
    first = obj.parent
    check(run_operator(bone_names='AUTORIG', strategy='u_direction') == {'FINISHED'}, "second run did not finish")
    armatures = [o for o in bpy.data.objects if o.type == 'ARMATURE']
    mods = [m for m in obj.modifiers if m.type == 'ARMATURE']
    check(len(armatures) == 1 and armatures[0] == first == obj.parent,
          f"after two runs: {len(armatures)} armatures ({[a.name for a in armatures]})")
    check(len(mods) == 1 and mods[0].object == first, f"after two runs: {len(mods)} Armature modifiers")
    rig = autorig.load_rig(BRACHUR, BRACHUR_GUIDES)
    result = autorig.rigid_skin(positions, faces, rig, strategy="u_direction")
    skeleton = result.skeleton()
    ids = {j["id"]: j["id"] for j in skeleton["joints"]}
    expected = {rig.joint_names[j] for j in set(int(j) for j in result.vertex_joints)}
    # u_direction puts some shells on end markers (a tail's end): those keep a bone.
    check_bones_equal_skeleton(first, skeleton, ids, "second run (autorig names)", weighted=expected)
    groups = {g.name for g in obj.vertex_groups}
    check(groups == expected | {"user_group"}, f"after two runs: groups left from the first run: "
                                               f"{sorted(groups - expected - {'user_group'})[:6]}")
    compare_groups(obj, result, rig.joint_names, "second run")
    report(f"two runs: {len(armatures)} armature, {len(mods)} modifier, {len(groups)} vertex groups (the user's kept)")
    # The user deletes the armature: a rerun makes a new one, and the dangling modifier is reused.
    bpy.data.objects.remove(first)
    check(run_operator(bone_names='BLENDER') == {'FINISHED'}, "third run did not finish")
    armatures = [o for o in bpy.data.objects if o.type == 'ARMATURE']
    mods = [m for m in obj.modifiers if m.type == 'ARMATURE']
    check(len(armatures) == 1 and obj.parent == armatures[0], f"after deleting it: {len(armatures)} armatures")
    check(len(mods) == 1 and mods[0].object == obj.parent, f"after deleting it: {len(mods)} Armature modifiers")
    check(obj.vertex_groups.get("user_group") == keep, "the user's own vertex group is gone")
    report(f"after the armature was deleted: {len(armatures)} armature, {len(mods)} modifier")


def case_overrides():
    """An override that matches no shell is shown: a WARNING from the operator naming it, the list in
    the result (unmatched_overrides) and in the report text; one that matches is applied."""
    path, positions, faces = example_mesh()
    rig = autorig.load_rig(BRACHUR, BRACHUR_GUIDES)
    plain = autorig.rigid_skin(positions, faces, rig)
    shell = plain.report()["shells"][0]
    target = "tail_C_end"  # an end marker: no bone of its own unless, as here, a shell is put on it
    overrides = os.path.join(out_dir(), "overrides_one_unmatched.json")
    with open(overrides, "w") as f:
        key = {"center": shell["center"], "vertices": shell["welded_vertices"]}
        json.dump({"overrides": [{"shell": key, "joint": target},
                                 {"shell": {"center": [1000.0, 1000.0, 1000.0], "vertices": 8},
                                  "joint": "spine_C_1", "note": "a piece deleted since"}]}, f)
    obj = make_mesh_object("creature", [[x, -z, y] for x, y, z in positions], faces)
    select_only(obj)
    # In background mode Blender prints an operator's reports on stdout ("Warning: ..."): catch them there.
    printed = os.path.join(out_dir(), "operator_reports.txt")
    sys.stdout.flush()
    saved = os.dup(1)
    with open(printed, "w") as sink:
        os.dup2(sink.fileno(), 1)
        try:
            finished = run_operator(overrides=overrides, bone_names='AUTORIG')
        finally:
            sys.stdout.flush()
            os.dup2(saved, 1)
            os.close(saved)
    lines = open(printed).read().splitlines()
    print("\n".join(lines))
    check(finished == {'FINISHED'}, "the operator did not finish")
    warnings = [line for line in lines if line.startswith("Warning:")]
    check(len(warnings) == 1 and "/overrides/1" in warnings[0] and "matches no shell" in warnings[0],
          f"the operator's warnings: {warnings} (all it printed: {lines})")
    text = json.loads(bpy.data.texts["autorig_report.json"].as_string())
    check(len(text.get("unmatched_overrides", [])) == 1, f"the report text's unmatched_overrides: "
                                                          f"{text.get('unmatched_overrides')}")
    groups = groups_per_vertex(obj, {target})
    members = plain.shells.members(0)
    check(all(groups[v] and groups[v][0][0] == target for v in members), "the matching override was not applied")
    check(target in obj.parent.data.bones, f"no bone for {target}, which an override gave a shell")
    arm, result = autorig_blender.skin_mesh_object(obj, template=BRACHUR, guides=BRACHUR_GUIDES, overrides=overrides)
    check(len(result.unmatched_overrides) == 1, f"skin_mesh_object's result: {result.unmatched_overrides}")
    report(f"overrides: the operator warned {warnings}")


def case_mirror():
    """Blender names (the default): every left bone's flipped name is a right bone at the mirrored
    place, Paste Flipped poses the mirror bone as a mirror; no bone is made for a chain's end marker
    (its parent's tail is there)."""
    path, positions, faces = example_mesh()
    obj = make_mesh_object("creature", [[x, -z, y] for x, y, z in positions], faces)
    select_only(obj)
    check(run_operator() == {'FINISHED'}, "the operator did not finish")
    arm = obj.parent
    bones = arm.data.bones
    rig = autorig.load_rig(BRACHUR, BRACHUR_GUIDES)
    skeleton = rig.skeleton()
    names = expected_blender_names(skeleton)
    check_bones_equal_skeleton(arm, skeleton, names, "mirror")
    sides = {names[j["id"]]: j["side"] for j in skeleton["joints"]}
    pairs, worst, worst_frame = 0, 0.0, 0.0
    flip = Matrix.Scale(-1, 4, Vector((1, 0, 0)))
    for b in bones:
        flipped = bpy.utils.flip_name(b.name)
        if sides[b.name] == "center":
            check(flipped == b.name, f"centre bone {b.name} flips to {flipped}")
            continue
        mirror = bones.get(flipped)
        if not check(mirror is not None and sides[mirror.name] != sides[b.name],
                     f"{b.name} ({sides[b.name]}) flips to {flipped}, which is no bone of the other side"):
            continue
        pairs += 1
        for mine, theirs in ((b.head_local, mirror.head_local), (b.tail_local, mirror.tail_local)):
            worst = max(worst, (Vector((-mine.x, mine.y, mine.z)) - theirs).length)
        # The rest frames mirror as Blender mirrors them (X-mirror editing keeps roll = -roll).
        mirrored = flip @ b.matrix_local @ flip
        worst_frame = max(worst_frame, max(abs(x - y) for ra, rb in zip(mirrored, mirror.matrix_local)
                                           for x, y in zip(ra, rb)))
    check(pairs > 0 and worst < 1e-4, f"{pairs} mirrored bones, mirror positions off by up to {worst}")
    check(worst_frame < 1e-4, f"mirrored bones' rest frames are off Blender's mirror by up to {worst_frame}")
    left = [b.name for b in bones if sides[b.name] == "left"]
    report(f"mirror: {pairs} bones flip to their mirror bone (e.g. {left[:4]}), positions within {worst:.2g}, "
           f"rest frames within {worst_frame:.2g}")
    # Other naming patterns: the side labels are found from the left/right ids themselves.
    for joints, wanted in (
            ([("c_spine_1_jnt", "center"), ("l_arm_1_jnt", "left"), ("r_arm_1_jnt", "right"),
              ("l_arm_end_jnt", "left"), ("r_arm_end_jnt", "right"), ("l_eye_jnt", "left")],
             ["c_spine_1_jnt", "arm_1_jnt.L", "arm_1_jnt.R", "arm_end_jnt.L", "arm_end_jnt.R", "eye_jnt.L"]),
            ([("Lid_L_1", "left"), ("Lid_R_1", "right"), ("leg_left_01", "left"), ("leg_right_01", "right")],
             ["Lid_1.L", "Lid_1.R", "leg_left_01.L", "leg_right_01.R"]),
            ([("leg_left_01", "left"), ("leg_right_01", "right"), ("arm_left_01", "left"),
              ("arm_right_01", "right"), ("spine_01", "center")],
             ["leg_01.L", "leg_01.R", "arm_01.L", "arm_01.R", "spine_01"])):
        got = autorig_blender.blender_bone_names({"joints": [{"id": i, "side": side} for i, side in joints]})
        check([got[i] for i, _ in joints] == wanted, f"Blender names of {[i for i, _ in joints]}: "
                                                     f"{[got[i] for i, _ in joints]}, expected {wanted}")
    # Paste Flipped: pose a left bone, copy, paste flipped onto the right.
    name = names["arm_L_elbow"]
    bpy.context.view_layer.objects.active = arm
    bpy.ops.object.mode_set(mode='POSE')
    for b in bones:
        b.select = b.name == name
    pose = arm.pose.bones[name]
    pose.rotation_mode = 'QUATERNION'
    pose.rotation_quaternion = Quaternion(Vector((0.3, 1.0, 0.2)).normalized(), math.radians(35))
    bpy.ops.pose.copy()
    bpy.ops.pose.paste(flipped=True)
    bpy.ops.object.mode_set(mode='OBJECT')
    bpy.context.view_layer.update()
    mine = arm.pose.bones[name].matrix
    theirs = arm.pose.bones[bpy.utils.flip_name(name)].matrix
    off = max(abs(a - b) for ra, rb in zip(flip @ mine @ flip, theirs) for a, b in zip(ra, rb))
    check(off < 1e-4, f"Paste Flipped: {bpy.utils.flip_name(name)} is {off} off the mirror of {name}")
    report(f"Paste Flipped from {name}: the mirror bone's pose matrix is the mirror (within {off:.2g})")


def case_gltf_numpy():
    """Debian's Blender 3.4 glTF importer with Debian's numpy: without numpy.bool it fails; the add-on's
    import_gltf (and Blender's own operator, once the add-on is enabled) imports an autorig .glb."""
    path, positions, faces = example_mesh()
    rig = autorig.load_rig(BRACHUR, BRACHUR_GUIDES)
    glb = os.path.join(out_dir(), "creature_numpy.glb")
    autorig.rigid_skin(autorig.read_mesh(path), rig).write_glb(glb)
    if NUMPY_HAS_BOOL:
        report(f"numpy {numpy.__version__} has numpy.bool: the patch is not needed here; importing anyway")
    else:
        check("bool" in numpy.__dict__, "enabling the add-on did not give numpy its bool")
        del numpy.bool  # as a fresh Blender has it: the importer fails
        try:
            bpy.ops.import_scene.gltf(filepath=glb)
            failed = None
        except Exception as e:
            failed = str(e)
        check(failed is not None and "bool" in failed, f"without numpy.bool the importer gave {failed!r}")
        report(f"numpy {numpy.__version__} without numpy.bool: Blender's glTF importer fails: "
               f"{(failed or '').strip().splitlines()[-1:]}")
        reset_scene()
    objects = autorig_blender.import_gltf(glb)
    arms = [o for o in objects if o.type == 'ARMATURE']
    meshes = [o for o in objects if o.type == 'MESH']
    check(len(arms) == 1 and len(meshes) == 1 and len(arms[0].data.bones) == len(rig),
          f"import_gltf: {len(arms)} armatures, {len(meshes)} meshes")
    report(f"glTF import through the add-on: {len(arms[0].data.bones) if arms else 0} bones, "
           f"{len(meshes[0].data.vertices) if meshes else 0} vertices")
    # Enabling the add-on (as at start-up) patches numpy for File > Import too.
    if not NUMPY_HAS_BOOL:
        del numpy.bool
        reset_scene()
        bpy.ops.import_scene.gltf(filepath=glb)
        check(len([o for o in bpy.data.objects if o.type == 'ARMATURE']) == 1,
              "Blender's own glTF operator after enabling the add-on")
        report("Blender's own glTF operator imports it once the add-on is enabled")


def main():
    try:
        {"template": case_template, "armature": case_armature_models, "smooth": case_smooth, "gltf": case_gltf,
         "obj_import": case_obj_import, "rerun": case_rerun, "overrides": case_overrides, "mirror": case_mirror,
         "gltf_numpy": case_gltf_numpy}[ARGS.case]()
    except SystemExit:
        raise
    except Exception:
        traceback.print_exc()
        failures.append("an exception")
    if failures:
        print(f"{len(failures)} check(s) failed")
        sys.exit(1)
    print("all checks passed")
    sys.exit(0)


main()
