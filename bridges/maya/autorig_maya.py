"""autorig for Maya: skin the selected mesh to a rig template.

In Maya's Script Editor (Python), with bridges/maya on the Python path (see install notes below)::

    import autorig_maya
    autorig_maya.rig_selected("configs/brachur.json", guides="configs/brachur.guides.json")
    autorig_maya.rig_selected("configs/brachur.json", guides="configs/brachur.guides.json",
                              mode="smooth")  # every shell blended; "rigid": each on one joint

What it does, in order:

1. takes the selected mesh (a transform with a mesh shape, or the shape itself) and reads its points
   (MFnMesh.getPoints, world space) and faces (MFnMesh.getVertices) in Maya's own vertex order;
2. runs autorig on them: through the ``autorig`` Python module (bridges/python) when Maya's
   Python can import it (``load_rig``, then ``rigid_skin`` on the points and faces, whose
   ``weights()``, ``skeleton()``, ``report()`` and ``summary()`` are the CLI's, and
   ``maya_node_names`` for the joints' names), otherwise through the ``autorig`` CLI (``autorig rig
   TEMPLATE --mesh tmp.obj -o tmp.xml --skeleton tmp.skeleton.json --report tmp.report.json
   --mode MODE``),
   reading the files it writes (the weights and the joints' Maya names from its deformerWeights
   XML) and the summary it prints. Either way the mesh keeps Maya's vertex order, so weight i is
   Maya's vertex i, and autorig's summary (with the shells flagged for review) is printed;
3. creates the skeleton's joints (parents first, at their bind positions, the bind orientation as
   jointOrient), one skinCluster over all of them, and sets every weight in one
   ``MFnSkinCluster.setWeights(dagPath, components, influenceIndices, weights, normalize)`` call
   (a dense array of vertex count x influence count values, in the skinCluster's influence
   order), not vertex by vertex: a smooth shell's vertex has a weight on each of its joints.

``mode`` is autorig's: "auto" (the default) blends each shell whose skin bends at a joint inside it
over the joints near it and keeps the rest whole on one joint; "rigid" puts every shell whole on
one joint; "smooth" blends every shell. The report's per-shell "treatment" says which and why.

The functions before the "Maya" section import nothing from Maya and are tested without it
(tests/bridges/maya). Joint names are the ones autorig's deformerWeights writer gives
(skinning/maya_weights.h), from the module or from the XML the CLI wrote, so ``autorig skin ...
-o weights.xml`` loads onto this skinCluster with ``deformerWeights -import``. Nothing of autorig
is re-implemented here: names and the summary come from autorig itself.
"""

import json
import math
import os
import shutil
import subprocess
import tempfile
import xml.etree.ElementTree as ElementTree

__all__ = [
    "AutorigError",
    "write_obj",
    "read_weights_json",
    "read_deformer_weights",
    "read_skeleton_json",
    "joint_plan",
    "quaternion_to_euler_xyz",
    "dense_weights",
    "find_autorig_cli",
    "skin_with_cli",
    "skin_with_module",
    "rig_selected",
]


class AutorigError(RuntimeError):
    """autorig refused the input or failed; the message is autorig's own."""


# ---------------------------------------------------------------------------------------------
# The mesh as autorig reads it


def write_obj(path, points, face_counts, face_connects):
    """Writes an OBJ whose vertex i is points[i] (Maya's vertex order) and whose faces are
    face_counts/face_connects as MFnMesh.getVertices() gives them (0-based vertex indices)."""
    total = 0
    for count in face_counts:
        if count < 3:
            raise AutorigError("a face with %d vertices" % count)
        total += count
    if total != len(face_connects):
        raise AutorigError("face counts add up to %d vertices, the face list has %d"
                           % (total, len(face_connects)))
    n = len(points)
    lines = ["# written by autorig_maya: vertices in Maya's order", "o mesh"]
    for p in points:
        lines.append("v %.9g %.9g %.9g" % (p[0], p[1], p[2]))
    at = 0
    for count in face_counts:
        face = face_connects[at:at + count]
        at += count
        for v in face:
            if v < 0 or v >= n:
                raise AutorigError("face vertex %d outside 0..%d" % (v, n - 1))
        lines.append("f " + " ".join(str(v + 1) for v in face))
    with open(path, "w") as out:
        out.write("\n".join(lines) + "\n")


# ---------------------------------------------------------------------------------------------
# What autorig gives back


def read_weights_json(path_or_data):
    """The weights file (``"format": "autorig-weights"``) as
    ``{"vertex_count": N, "joints": [(joint_id, {vertex: weight})...]}`` in the file's joint
    order."""
    data = _load(path_or_data)
    if data.get("format") != "autorig-weights":
        raise AutorigError("not an autorig weights file (format %r)" % data.get("format"))
    n = int(data["vertex_count"])
    joints = []
    for entry in data["joints"]:
        vertices, values = entry["vertices"], entry["weights"]
        if len(vertices) != len(values):
            raise AutorigError("joint %s: %d vertices, %d weights"
                               % (entry["joint"], len(vertices), len(values)))
        per_vertex = {}
        for v, w in zip(vertices, values):
            if v < 0 or v >= n:
                raise AutorigError("joint %s: vertex %d outside 0..%d" % (entry["joint"], v, n - 1))
            per_vertex[int(v)] = float(w)
        joints.append((entry["joint"], per_vertex))
    return {"vertex_count": n, "joints": joints}


def read_deformer_weights(path, skeleton_joints):
    """The deformerWeights XML ``autorig rig ... -o FILE.xml`` writes (skinning/maya_weights.h),
    for the skeleton it was written with (read_skeleton_json's joints): ``(weights, names)``, the
    weights as read_weights_json gives them (by joint ID, in the file's joint order) and each
    skeleton joint's Maya name (its ``<weights source>``; ``layer`` is its skeleton index). The
    file holds a weight to 6 decimals, which for rigid weights (0 or 1) is exact and for a smooth
    vertex's several weights within 5e-7 of each."""
    root = ElementTree.parse(path).getroot()
    shape = root.find("shape")
    if root.tag != "deformerWeight" or shape is None:
        raise AutorigError("%s: not a deformerWeights file" % path)
    n = int(shape.attrib["size"])
    elements = root.findall("weights")
    if len(elements) != len(skeleton_joints):
        raise AutorigError("%s: %d influences for a skeleton of %d joints"
                           % (path, len(elements), len(skeleton_joints)))
    names = [None] * len(skeleton_joints)
    joints = [None] * len(skeleton_joints)
    for element in elements:
        layer = int(element.attrib["layer"])
        if layer < 0 or layer >= len(skeleton_joints) or names[layer] is not None:
            raise AutorigError("%s: influence layer %d is not one per skeleton joint" % (path, layer))
        names[layer] = element.attrib["source"]
        per_vertex = {}
        for point in element.findall("point"):
            v = int(point.attrib["index"])
            if v < 0 or v >= n:
                raise AutorigError("%s: vertex %d outside 0..%d" % (path, v, n - 1))
            per_vertex[v] = float(point.attrib["value"])
        joints[layer] = (skeleton_joints[layer]["id"], per_vertex)
    return {"vertex_count": n, "joints": joints}, names


def read_skeleton_json(path_or_data):
    """The skeleton file (``"format": "autorig-skeleton"``): its joints as dicts with id, parent
    (None for a root), position [x, y, z] (world) and local rotation [x, y, z, w], in the file's
    order (parents first)."""
    data = _load(path_or_data)
    if data.get("format") != "autorig-skeleton":
        raise AutorigError("not an autorig skeleton file (format %r)" % data.get("format"))
    joints = []
    for j in data["joints"]:
        local = j.get("local") or {}
        joints.append({
            "id": j["id"],
            "parent": j.get("parent"),
            "position": [float(c) for c in j["position"]],
            "rotation": [float(c) for c in local.get("rotation", [0.0, 0.0, 0.0, 1.0])],
        })
    return joints


def _load(path_or_data):
    if isinstance(path_or_data, dict):
        return path_or_data
    if isinstance(path_or_data, str) and path_or_data.lstrip().startswith("{"):
        return json.loads(path_or_data)
    with open(path_or_data) as f:
        return json.load(f)


def quaternion_to_euler_xyz(q):
    """Degrees (rx, ry, rz) for Maya's xyz rotation order (rotate about X, then Y, then Z; the
    order jointOrient is applied in) of the unit quaternion q = [x, y, z, w]."""
    x, y, z, w = q
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if norm == 0:
        raise AutorigError("a zero quaternion")
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    # Rotation matrix (column vectors) R = Rz * Ry * Rx.
    r00 = 1 - 2 * (y * y + z * z)
    r10 = 2 * (x * y + z * w)
    r20 = 2 * (x * z - y * w)
    r21 = 2 * (y * z + x * w)
    r22 = 1 - 2 * (x * x + y * y)
    sy = max(-1.0, min(1.0, -r20))
    ry = math.asin(sy)
    if abs(sy) < 0.9999999:
        rx = math.atan2(r21, r22)
        rz = math.atan2(r10, r00)
    else:  # gimbal lock: X and Z turn about the same axis; put it all in X
        r01 = 2 * (x * y - z * w)
        r11 = 1 - 2 * (x * x + z * z)
        rx = math.atan2(r01 * sy, r11)
        rz = 0.0
    return tuple(math.degrees(a) for a in (rx, ry, rz))


def joint_plan(skeleton_joints, names):
    """The joints to create, parents before children: a list of dicts with ``id``, ``name`` (the
    Maya name: ``names`` gives one per skeleton joint, in the file's order, as autorig's
    maya_node_names or its deformerWeights XML give them), ``parent`` (the parent's Maya name or
    None), ``position`` (world) and ``orient`` (jointOrient in degrees, from the local rotation).
    The skeleton file is already parents-first; any order is accepted, and a missing parent or a
    cycle is an error."""
    if len(names) != len(skeleton_joints):
        raise AutorigError("%d names for %d joints" % (len(names), len(skeleton_joints)))
    by_id = {}
    for j in skeleton_joints:
        if j["id"] in by_id:
            raise AutorigError("joint %s appears twice" % j["id"])
        by_id[j["id"]] = j
    for j in skeleton_joints:
        if j["parent"] is not None and j["parent"] not in by_id:
            raise AutorigError("joint %s: parent %s is not in the skeleton" % (j["id"], j["parent"]))
    ordered, placed, visiting = [], set(), set()

    def place(joint_id):
        if joint_id in placed:
            return
        if joint_id in visiting:
            raise AutorigError("joint %s is its own ancestor" % joint_id)
        visiting.add(joint_id)
        parent = by_id[joint_id]["parent"]
        if parent is not None:
            place(parent)
        visiting.discard(joint_id)
        placed.add(joint_id)
        ordered.append(by_id[joint_id])

    for j in skeleton_joints:
        place(j["id"])
    names = dict(zip((j["id"] for j in skeleton_joints), names))
    return [{
        "id": j["id"],
        "name": names[j["id"]],
        "parent": names[j["parent"]] if j["parent"] is not None else None,
        "position": list(j["position"]),
        "orient": quaternion_to_euler_xyz(j.get("rotation", [0.0, 0.0, 0.0, 1.0])),
    } for j in ordered]


def dense_weights(weights, influence_ids):
    """The one array setWeights takes: for every vertex in order, the weight of each influence in
    ``influence_ids`` order (the skinCluster's order), so value [v * J + k] is vertex v's weight on
    influence k. ``weights`` is read_weights_json's result. Every joint with a weight must be an
    influence, and every vertex must have weights."""
    n = weights["vertex_count"]
    column = {}
    for k, joint_id in enumerate(influence_ids):
        if joint_id in column:
            raise AutorigError("influence %s listed twice" % joint_id)
        column[joint_id] = k
    count = len(influence_ids)
    out = [0.0] * (n * count)
    covered = [False] * n
    for joint_id, per_vertex in weights["joints"]:
        if not per_vertex:
            continue
        if joint_id not in column:
            raise AutorigError("joint %s has weights but is not an influence of the skinCluster" % joint_id)
        k = column[joint_id]
        for v, w in per_vertex.items():
            out[v * count + k] += w
            covered[v] = True
    missing = [v for v in range(n) if not covered[v]]
    if missing:
        raise AutorigError("%d vertices have no weight (first: %d)" % (len(missing), missing[0]))
    # Each vertex's row sums to 1 exactly: deformerWeights XML keeps 6 decimals, so a blended
    # vertex read from it is a few 1e-6 off, and setWeights does not normalise.
    for v in range(n):
        row = out[v * count:(v + 1) * count]
        total = sum(row)
        if total > 0 and total != 1.0:
            out[v * count:(v + 1) * count] = [w / total for w in row]
    return out


# ---------------------------------------------------------------------------------------------
# Running autorig


def find_autorig_cli(explicit=None):
    """The autorig executable: `explicit`, else $AUTORIG_CLI, else `autorig` on PATH."""
    for candidate in (explicit, os.environ.get("AUTORIG_CLI")):
        if candidate:
            if os.path.isfile(candidate) and os.access(candidate, os.X_OK):
                return candidate
            raise AutorigError("autorig CLI not found at %s" % candidate)
    found = shutil.which("autorig")
    if not found:
        raise AutorigError("the autorig CLI is not on PATH; set AUTORIG_CLI or pass autorig_cli=")
    return found


def skin_with_cli(points, face_counts, face_connects, rig, guides=None, strategy=None,
                  review_threshold=None, overrides=None, autorig_cli=None, work_dir=None,
                  mode="auto"):
    """Runs ``autorig rig ... --mode MODE`` on the mesh; returns (weights, skeleton joints, joint names, summary
    text, report): the weights and names from the deformerWeights XML it writes
    (read_deformer_weights), the skeleton as read_skeleton_json gives it, what autorig printed, and
    the report file's content. Files go to a temporary folder (or `work_dir`, kept
    for inspection). A failure raises AutorigError with the CLI's message (without its
    "autorig: error: " prefix, so that it reads as the module's)."""
    exe = find_autorig_cli(autorig_cli)
    own_dir = work_dir is None
    folder = tempfile.mkdtemp(prefix="autorig_maya_") if own_dir else work_dir
    try:
        if not own_dir:
            os.makedirs(folder, exist_ok=True)
        mesh = os.path.join(folder, "mesh.obj")
        weights_path = os.path.join(folder, "mesh.weights.xml")
        skeleton_path = os.path.join(folder, "mesh.skeleton.json")
        report_path = os.path.join(folder, "mesh.report.json")
        write_obj(mesh, points, face_counts, face_connects)
        args = [exe, "rig", rig, "--mesh", mesh, "-o", weights_path, "--skeleton", skeleton_path,
                "--report", report_path, "--mode", mode]
        if guides:
            args += ["--guides", guides]
        if strategy:
            args += ["--strategy", strategy]
        if review_threshold is not None:
            args += ["--review-threshold", repr(float(review_threshold))]
        if overrides:
            args += ["--overrides", overrides]
        run = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             universal_newlines=True)
        if run.returncode != 0:
            prefix = "autorig: error: "
            errors = [l[len(prefix):] for l in run.stderr.splitlines() if l.startswith(prefix)]
            raise AutorigError("\n".join(errors) or run.stderr.strip()
                               or "autorig exited with %d" % run.returncode)
        skeleton = read_skeleton_json(skeleton_path)
        weights, names = read_deformer_weights(weights_path, skeleton)
        if weights["vertex_count"] != len(points):
            raise AutorigError("autorig returned weights for %d vertices, the mesh has %d"
                               % (weights["vertex_count"], len(points)))
        return weights, skeleton, names, run.stdout + run.stderr, _load(report_path)
    finally:
        if own_dir:
            shutil.rmtree(folder, ignore_errors=True)


def skin_with_module(autorig_module, points, face_counts, face_connects, rig, guides=None,
                     strategy=None, review_threshold=None, overrides=None, name=None, mode="auto"):
    """The same through the ``autorig`` Python module: ``load_rig(rig, guides)``, then
    ``rigid_skin(points, face_connects, rig, face_sizes=face_counts, mode=mode, ...)`` in Maya's
    vertex order.
    Returns (weights, skeleton joints, joint names, summary text, report): the result's weights(),
    skeleton() and report() are the CLI's JSON documents, the names the module's maya_node_names,
    and the summary the result's summary() with the CLI's warnings for overrides that matched no
    shell. ``name`` names the mesh in messages and the report."""
    options = {"face_sizes": list(face_counts), "mode": mode}
    if strategy:
        options["strategy"] = strategy
    if review_threshold is not None:
        options["review_threshold"] = float(review_threshold)
    if overrides:
        options["overrides"] = overrides
    if name:
        options["name"] = name
    try:
        loaded = autorig_module.load_rig(rig, guides or "")
        result = autorig_module.rigid_skin(points, list(face_connects), loaded, **options)
    except autorig_module.Error as e:  # str(e) is the CLI's message
        raise AutorigError(str(e)) from e
    skeleton = read_skeleton_json(result.skeleton())
    names = autorig_module.maya_node_names([j["id"] for j in skeleton])
    summary = result.summary()
    summary += "".join("autorig: warning: %s\n" % m for m in result.unmatched_overrides)
    return read_weights_json(result.weights()), skeleton, names, summary, result.report()


def _import_autorig():
    """The ``autorig`` Python module (bridges/python) when this Python can import it, else None."""
    try:
        import autorig
    except ImportError:
        return None
    return autorig


# ---------------------------------------------------------------------------------------------
# Maya


def _maya():
    import maya.cmds as cmds
    import maya.api.OpenMaya as om
    import maya.api.OpenMayaAnim as oma
    return cmds, om, oma


def selected_mesh():
    """The MDagPath of the selected mesh's shape; AutorigError unless exactly one mesh is
    selected."""
    cmds, om, _ = _maya()
    selection = om.MGlobal.getActiveSelectionList()
    meshes = []
    for i in range(selection.length()):
        try:
            path = selection.getDagPath(i)
            path.extendToShape()
        except (RuntimeError, TypeError):  # not a DAG node, or no single shape under it
            continue
        if path.hasFn(om.MFn.kMesh):
            meshes.append(path)
    if len(meshes) != 1:
        raise AutorigError("select one mesh (%d selected)" % len(meshes))
    return meshes[0]


def mesh_points_and_faces(shape_path):
    """World-space points, face counts and face vertex list in Maya's vertex order."""
    _, om, _ = _maya()
    fn = om.MFnMesh(shape_path)
    points = [(p.x, p.y, p.z) for p in fn.getPoints(om.MSpace.kWorld)]
    counts, connects = fn.getVertices()
    return points, list(counts), list(connects)


def create_joints(plan):
    """Creates the joints of joint_plan(), parents first, each under its parent at its world
    position with its jointOrient; returns {joint id: full DAG path} (Maya renames a joint whose
    name is taken, so the path is what to use afterwards)."""
    cmds, om, _ = _maya()
    created = {}
    by_name = {}
    for j in plan:
        cmds.select(clear=True)
        if j["parent"] is not None:
            cmds.select(by_name[j["parent"]], replace=True)
        # autorig works in the mesh's units, which getPoints gives in Maya's internal unit (cm);
        # cmds.joint takes the scene's UI unit.
        position = [om.MDistance.internalToUI(c) for c in j["position"]]
        node = cmds.joint(name=j["name"], position=position, absolute=True, orientation=j["orient"])
        path = cmds.ls(node, long=True)[0]
        by_name[j["name"]] = path
        created[j["id"]] = path
    cmds.select(clear=True)
    return created


def set_weights_in_one_call(skin_cluster, shape_path, weights, node_to_id):
    """Sets every vertex's weights on `skin_cluster` with one MFnSkinCluster.setWeights call, in
    the skinCluster's own influence order. Returns the number of values set."""
    _, om, oma = _maya()
    selection = om.MSelectionList()
    selection.add(skin_cluster)
    fn = oma.MFnSkinCluster(selection.getDependNode(0))
    influence_paths = fn.influenceObjects()
    ids, indices = [], []
    for path in influence_paths:
        name = path.fullPathName()
        if name not in node_to_id:
            raise AutorigError("influence %s of %s is not an autorig joint" % (name, skin_cluster))
        ids.append(node_to_id[name])
        indices.append(fn.indexForInfluenceObject(path))
    values = dense_weights(weights, ids)
    component_fn = om.MFnSingleIndexedComponent()
    components = component_fn.create(om.MFn.kMeshVertComponent)
    component_fn.addElements(list(range(weights["vertex_count"])))
    fn.setWeights(shape_path, components, om.MIntArray(indices), om.MDoubleArray(values), False)
    return len(values)


def rig_selected(rig, guides=None, strategy=None, review_threshold=None, overrides=None,
                 deformer="skinCluster1", autorig_cli=None, use_module=None, work_dir=None,
                 mode="auto"):
    """Skins the selected mesh to `rig` (a template, or a skeleton file from ``autorig build``).
    mode: "auto", "rigid" or "smooth" (autorig's --mode, see above).
    use_module: True to require the Python module, False for the CLI, None for the module when it
    imports. Prints autorig's summary (counts, strategy, the shells flagged for review) and
    returns a dict with the skinCluster, the joints ({id: node}), that summary and the report
    (``report["flagged"]`` lists the flagged shells, ``report["shells"]`` every shell)."""
    cmds, _, _ = _maya()
    shape = selected_mesh()
    points, counts, connects = mesh_points_and_faces(shape)
    module = None if use_module is False else _import_autorig()
    if use_module and module is None:
        raise AutorigError("the autorig Python module is not importable in this Python")
    if module is not None:
        weights, skeleton, names, summary, report = skin_with_module(
            module, points, counts, connects, rig, guides, strategy, review_threshold, overrides,
            name=shape.fullPathName(), mode=mode)
    else:
        weights, skeleton, names, summary, report = skin_with_cli(
            points, counts, connects, rig, guides, strategy, review_threshold, overrides, autorig_cli,
            work_dir, mode=mode)
    plan = joint_plan(skeleton, names)
    # One undo step removes the joints and the skinCluster (and with it the weights set through
    # the API, which is not undoable by itself).
    cmds.undoInfo(openChunk=True, chunkName="autorig_maya.rig_selected")
    try:
        joints = create_joints(plan)
        ordered_nodes = [joints[j["id"]] for j in skeleton]
        skin = cmds.skinCluster(ordered_nodes + [shape.fullPathName()], name=deformer,
                                toSelectedBones=True, bindMethod=0, normalizeWeights=1,
                                obeyMaxInfluences=False, maximumInfluences=len(ordered_nodes))[0]
        node_to_id = {node: joint_id for joint_id, node in joints.items()}
        set_weights_in_one_call(skin, shape, weights, node_to_id)
    finally:
        cmds.undoInfo(closeChunk=True)
    if summary:
        print(summary.rstrip("\n"))
    return {"skin_cluster": skin, "joints": joints, "summary": summary, "report": report}
