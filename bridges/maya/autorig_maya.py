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
    "control_plan",
    "control_commands",
    "constraint_plan",
    "build_controls",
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
# The control rig: the skeleton file's "controls" and "drivers" sections as Maya commands
#
# A command is a tuple (name, args, kwargs) for the maya.cmds function of that name. The plans
# use the names they ask for (a control's own name, "<control>_grp", "<joint>_parentConstraint",
# ...); build_controls maps them onto the names Maya actually gives. Distances are in model units
# times `unit` (build_controls passes Maya's UI unit per internal unit, as create_joints does).

CONTROL_KINDS = ("world", "root", "cog", "fk", "ik", "pole", "settings", "head")
CONTROL_SHAPES = ("circle", "square", "box", "sphere", "diamond", "arrows", "gear")
_XYZ = ["x", "y", "z"]


def _circle_points(count, radius):
    """count points on a circle of `radius` in the (u, v) plane, as (along, u, v)."""
    out = []
    for i in range(count):
        a = 2.0 * math.pi * i / count
        out.append((0.0, radius * math.cos(a), radius * math.sin(a)))
    return out


def _shape_cvs(kind):
    """(degree, periodic, CVs) of a unit shape in (along the bone, across 1, across 2)
    coordinates: a flat shape lies square to the bone, about 1 from its centre."""
    if kind == "circle":
        # A periodic cubic through 8 CVs passes inside them: at a knot, (P0 + 4 P1 + P2) / 6 is
        # (2 + cos 45deg) / 3 of their radius, so the CVs sit that much further out.
        return 3, True, _circle_points(8, 3.0 / (2.0 + math.cos(math.pi / 4)))
    if kind == "square":
        corners = [(0.0, 1.0, 1.0), (0.0, -1.0, 1.0), (0.0, -1.0, -1.0), (0.0, 1.0, -1.0)]
        return 1, False, corners + corners[:1]
    if kind == "box":
        h = 0.7  # half an edge: the corners about 1.2 out
        c = lambda a, u, v: (a * h, u * h, v * h)
        path = [c(-1, -1, -1), c(1, -1, -1), c(1, -1, 1), c(-1, -1, 1), c(-1, -1, -1),  # one face
                c(-1, 1, -1), c(1, 1, -1), c(1, 1, 1), c(-1, 1, 1), c(-1, 1, -1),       # the other
                c(1, 1, -1), c(1, -1, -1), c(1, -1, 1), c(1, 1, 1), c(-1, 1, 1),         # the edges
                c(-1, -1, 1)]                                                            # between
        return 1, False, path
    if kind == "sphere":
        # Three great circles as one line: A in the across plane, B through the bone axis from
        # A's start, a quarter of B again to reach C's start, then C.
        n = 16
        ring = [(math.cos(2 * math.pi * i / n), math.sin(2 * math.pi * i / n)) for i in range(n + 1)]
        a = [(0.0, c, s) for c, s in ring]
        b = [(s, c, 0.0) for c, s in ring]
        c3 = [(c, 0.0, s) for c, s in ring]
        return 1, False, a + b[1:] + b[1:n // 4 + 1] + c3[1:]
    if kind == "diamond":
        # An octahedron, its 12 edges in one closed line (every corner meets 4 of them).
        A, a, U, u, V, v = (1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)
        order = [A, U, V, u, v, U, a, u, A, V, a, v, A]
        return 1, False, [tuple(float(x) for x in p) for p in order]
    if kind == "arrows":
        # Four arrows out from the centre, one outline.
        w, neck, head = 0.15, 0.6, 0.35
        path = []
        for k in range(4):
            du, dv = [(1, 0), (0, 1), (-1, 0), (0, -1)][k]
            pu, pv = -dv, du  # across this arrow
            for along, across in ((w, -w), (neck, -w), (neck, -head), (1.0, 0.0), (neck, head), (neck, w)):
                path.append((0.0, along * du + across * pu, along * dv + across * pv))
        return 1, False, path + path[:1]
    if kind == "gear":
        # A ring of 8 teeth: each tooth rises from the inner radius to the outer and back.
        path = []
        for t in range(8):
            for f, r in ((0.0, 0.78), (0.12, 1.0), (0.38, 1.0), (0.5, 0.78)):
                a = 2 * math.pi * (t + f) / 8
                path.append((0.0, r * math.cos(a), r * math.sin(a)))
        return 1, False, path + path[:1]
    raise AutorigError("unknown control shape %r" % kind)


def _axis_index(axes):
    """The local axis (0, 1, 2) the bones aim down: the skeleton file's "axes": {"aim": "x"}."""
    aim = str((axes or {}).get("aim", "x")).lstrip("+-").lower()
    if aim not in _XYZ:
        raise AutorigError("unknown aim axis %r" % aim)
    return _XYZ.index(aim)


def curve_shape(kind, size, aim=0):
    """The NURBS curve of a control shape for cmds.curve: {"degree", "periodic", "points",
    "knots"}, scaled by `size` (its radius), the bone along local axis `aim` (0 x, 1 y, 2 z). A
    periodic curve repeats its first `degree` CVs at the end, as cmds.curve(periodic=True) wants."""
    degree, periodic, cvs = _shape_cvs(kind)
    across = [(aim + 1) % 3, (aim + 2) % 3]
    points = []
    for along, u, v in cvs:
        p = [0.0, 0.0, 0.0]
        p[aim], p[across[0]], p[across[1]] = along * size, u * size, v * size
        points.append(tuple(p))
    if periodic:
        points += points[:degree]
        # A periodic curve's knots: len(points) + degree - 1 of them, uniform, from -(degree - 1).
        knots = [float(k) for k in range(-(degree - 1), len(points))]
    else:
        # Degree 1: one knot per CV.
        knots = [float(k) for k in range(len(points))]
    return {"degree": degree, "periodic": periodic, "points": points, "knots": knots}


def _skeleton_data(skeleton):
    data = _load(skeleton)
    if data.get("format") != "autorig-skeleton":
        raise AutorigError("not an autorig skeleton file (format %r)" % data.get("format"))
    return data


def _check_controls(data):
    """The controls by name, every name they give checked: joints, parents, constraint joints,
    tips, poles, targets and switches must exist (the switch's attribute on its control). The
    error names the control."""
    joints = set(j["id"] for j in data.get("joints", []))
    controls = data.get("controls") or []
    by_name = {}
    for c in controls:
        if c.get("name") in by_name:
            raise AutorigError("control %s appears twice" % c.get("name"))
        by_name[c["name"]] = c
    attributes = {c["name"]: set(a["name"] for a in c.get("attributes") or []) for c in controls}

    def joint(c, j, what):
        if j not in joints:
            raise AutorigError("control %s: %s %r is not a joint of the skeleton" % (c["name"], what, j))

    def control(c, name, what):
        if name not in by_name:
            raise AutorigError("control %s: %s %r is not a control" % (c["name"], what, name))

    def reference(c, ref, what):
        if not isinstance(ref, dict) or len(ref) != 1 or not ("joint" in ref or "control" in ref):
            raise AutorigError("control %s: %s %r is neither {\"joint\"} nor {\"control\"}" % (c["name"], what, ref))
        if "joint" in ref:
            joint(c, ref["joint"], what)
        else:
            control(c, ref["control"], what)

    for c in controls:
        if c.get("kind") not in CONTROL_KINDS:
            raise AutorigError("control %s: unknown kind %r" % (c["name"], c.get("kind")))
        if c.get("shape", "circle") not in CONTROL_SHAPES:
            raise AutorigError("control %s: unknown shape %r" % (c["name"], c.get("shape")))
        if c.get("joint") is not None:
            joint(c, c["joint"], "joint")
        if c.get("parent") is not None:
            reference(c, c["parent"], "parent")
        for k in c.get("constraints") or []:
            if k.get("kind") not in ("fk", "ik", "orient"):
                raise AutorigError("control %s: unknown constraint kind %r" % (c["name"], k.get("kind")))
            for j in k.get("joints") or []:
                joint(c, j, "constraint joint")
            if k["kind"] == "ik":
                if not k.get("joints"):
                    raise AutorigError("control %s: an ik constraint with no joints" % c["name"])
                joint(c, k.get("tip"), "IK tip")
                if k.get("pole") is not None:
                    control(c, k["pole"], "pole")
            if k["kind"] == "fk" and len(k.get("joints") or []) != 1:
                raise AutorigError("control %s: an fk constraint takes one joint" % c["name"])
            if k["kind"] == "orient" and not k.get("joints"):
                reference(c, k.get("target"), "orient target")
            w = k.get("weight")
            if w is not None:
                control(c, w.get("control"), "switch control")
                if w.get("attribute") not in attributes[w["control"]]:
                    raise AutorigError("control %s: switch %s.%s is not an attribute of that control"
                                       % (c["name"], w["control"], w.get("attribute")))
    for d in data.get("drivers") or []:
        for key in ("joint", "source"):
            if d.get(key) not in joints:
                raise AutorigError("driver of %s: %s %r is not a joint of the skeleton"
                                   % (d.get("joint"), key, d.get(key)))
        if d.get("kind") not in ("twist", "orient"):
            raise AutorigError("driver of %s: unknown kind %r" % (d["joint"], d.get("kind")))
    return by_name


def _joint_nodes(data, joint_names):
    """{joint id: Maya node} from joint_names: a dict by ID (rig_selected's joints), a list in the
    file's joint order (maya_node_names' or the deformerWeights XML's), or None: the autorig
    module's maya_node_names when it imports, else the IDs themselves when Maya takes them."""
    ids = [j["id"] for j in data.get("joints", [])]
    if isinstance(joint_names, dict):
        missing = [i for i in ids if i not in joint_names]
        if missing:
            raise AutorigError("no Maya node given for joint %s" % missing[0])
        return dict(joint_names)
    if joint_names is None:
        module = _import_autorig()
        if module is not None:
            joint_names = module.maya_node_names(ids)
        else:
            bad = [i for i in ids if not (i[:1].isalpha() or i[:1] == "_")
                   or not all(ch.isalnum() or ch == "_" for ch in i)]
            if bad:
                raise AutorigError("joint %s is not a Maya name; pass joint_names=" % bad[0])
            joint_names = ids
    if len(joint_names) != len(ids):
        raise AutorigError("%d joint names for %d joints" % (len(joint_names), len(ids)))
    return dict(zip(ids, joint_names))


def _short(node):
    """A node's short name (the last part of a DAG path)."""
    return node.split("|")[-1]


def control_plan(skeleton, unit=1.0, joint_names=None):
    """What to create for each control of the skeleton's "controls" section, parents first: a
    list of dicts with ``name``, ``group`` (``<name>_grp``, the offset group holding the rest
    transform, so the control's own channels are zero at rest), ``parent`` (the control's name or
    the joint's Maya node the group hangs from, or None for the world), ``translate`` (world
    position times `unit`) and ``rotate`` (world orientation as Euler XYZ degrees), ``curve``
    (curve_shape: the shape scaled by ``size``, square to the bone's aim axis), ``colour`` (RGB 0..1
    for the shape's overrideColorRGB) and ``attributes`` ({"name", "value", "min", "max"} for
    addAttr). A skeleton without controls gives []."""
    data = _skeleton_data(skeleton)
    by_name = _check_controls(data)
    nodes = _joint_nodes(data, joint_names)
    aim = _axis_index(data.get("axes"))
    ordered, placed, visiting = [], set(), set()

    def place(c):
        # Parents first: a control waits for the control it hangs from.
        if c["name"] in placed:
            return
        if c["name"] in visiting:
            raise AutorigError("control %s is its own ancestor" % c["name"])
        visiting.add(c["name"])
        parent = c.get("parent") or {}
        if "control" in parent:
            place(by_name[parent["control"]])
        visiting.discard(c["name"])
        placed.add(c["name"])
        ordered.append(c)

    for c in data.get("controls") or []:
        place(c)
    plan = []
    for c in ordered:
        parent = c.get("parent") or {}
        size = float(c.get("size") or 1.0)
        plan.append({
            "name": c["name"],
            "group": c["name"] + "_grp",
            "parent": parent.get("control") or (nodes[parent["joint"]] if "joint" in parent else None),
            "translate": [float(x) * unit for x in c["position"]],
            "rotate": quaternion_to_euler_xyz(c.get("orientation", [0.0, 0.0, 0.0, 1.0])),
            "curve": curve_shape(c.get("shape", "circle"), size * unit, aim),
            "colour": [min(max(float(x), 0.0), 1.0) for x in c.get("colour", [1.0, 1.0, 0.0])],
            "attributes": [{"name": a["name"], "value": float(a.get("value", 0.0)),
                            "min": a.get("min"), "max": a.get("max")}
                           for a in c.get("attributes") or []],
        })
    return plan


def control_commands(plan):
    """The commands that make control_plan()'s controls: per control, its offset group at the
    rest transform (world space), the curve put in it with no offset of its own, the shape's
    colour, the group under its parent (cmds.parent keeps the world transform) and its
    attributes. The shape is named "<control>Shape" (build_controls renames the one cmds.curve
    makes)."""
    out = []
    for c in plan:
        name, group, curve = c["name"], c["group"], c["curve"]
        shape = name + "Shape"
        out.append(("group", (), {"empty": True, "name": group}))
        out.append(("xform", (group,), {"worldSpace": True, "translation": tuple(c["translate"]),
                                        "rotation": tuple(c["rotate"])}))
        out.append(("curve", (), {"name": name, "degree": curve["degree"], "periodic": curve["periodic"],
                                  "point": list(curve["points"]), "knot": list(curve["knots"])}))
        out.append(("parent", (name, group), {"relative": True}))
        out.append(("setAttr", (shape + ".overrideEnabled", True), {}))
        out.append(("setAttr", (shape + ".overrideRGBColors", True), {}))
        out.append(("setAttr", (shape + ".overrideColorRGB",) + tuple(c["colour"]), {}))
        if c["parent"] is not None:
            out.append(("parent", (group, c["parent"]), {}))
        for a in c["attributes"]:
            flags = {"longName": a["name"], "attributeType": "double", "defaultValue": a["value"],
                     "keyable": True}
            if a["min"] is not None:
                flags["minValue"] = float(a["min"])
            if a["max"] is not None:
                flags["maxValue"] = float(a["max"])
            out.append(("addAttr", (name,), flags))
    return out


def constraint_plan(skeleton, joint_names=None, unit=1.0):
    """The commands that make the controls move the joints, after control_commands():

    - a joint's fk constraints: ``parentConstraint(control, joint, maintainOffset=True)``;
    - orient constraints on joints: ``orientConstraint(control, joint, maintainOffset=True)``.
      A joint that takes an fk and an orient constraint (a limb's wrist: its FK control and its IK
      control) cannot have two constraints driving its rotation, so its parentConstraint skips
      rotation and one orientConstraint takes both controls as targets, each with its weight. The
      one offset an orientConstraint keeps serves both: an FK and an IK control have their joint's
      rest orientation (docs/templates.md, "Controls");
    - ik: ``ikHandle(startJoint=joints[0], endEffector=tip, solver="ikRPsolver")`` parented under
      the control (hidden), and ``poleVectorConstraint(pole, handle)``. The pole is in the chain's
      plane, so the chain does not move at rest;
    - orient with no joints and a target (a head's ``follow``): the control's offset group takes
      the target's rotation. Unweighted: ``orientConstraint(target, group, maintainOffset=True)``.
      Weighted: a rotation-only ``parentConstraint(parent, target, group, maintainOffset=True)``,
      the group's own parent space weighted by the switch's complement and the target by the
      switch, so the weights add up to 1 (a constraint whose weights are all 0 holds its last
      value) and each target keeps its own offset;
    - a switch ``{"control", "attribute", "on"}`` drives the target's weight attribute
      (``<constraint>.<target>W<i>``; an ikHandle's ``ikBlend``) with the attribute (on 1), or
      through a ``reverse`` node, 1 - value (on 0). A weighted constraint on a joint gets its rest
      position (the bind pose: the joint's local translation, rotate 0) for when all its weights
      are 0;
    - drivers: twist: a ``multiplyDivide`` node, source.rotateX (the file's aim axis) times the
      weight, into the joint's rotateX: the source's roll as an Euler angle, exact for a roll
      alone and close while the swing is small. orient: a rotation-only
      ``parentConstraint(source, parent, joint, maintainOffset=True)`` with the weights ``weight``
      and 1 - ``weight``: the joint turns by that share of the source's turn relative to the
      joint's own parent (the corrective shoulder joints: half the shoulder's).

    Returns a list of (command, args, kwargs)."""
    data = _skeleton_data(skeleton)
    by_name = _check_controls(data)
    nodes = _joint_nodes(data, joint_names)
    joints = {j["id"]: j for j in data["joints"]}
    commands = []
    reverses = set()

    def drive(weight, destination):
        source = "%s.%s" % (weight["control"], weight["attribute"])
        if int(weight.get("on", 1)):
            commands.append(("connectAttr", (source, destination), {"force": True}))
            return
        reverse = "%s_%s_reverse" % (weight["control"], weight["attribute"])
        if reverse not in reverses:  # one reverse node per switch
            reverses.add(reverse)
            commands.append(("createNode", ("reverse",), {"name": reverse}))
            commands.append(("connectAttr", (source, reverse + ".inputX"), {}))
        commands.append(("connectAttr", (reverse + ".outputX", destination), {"force": True}))

    def constrain(kind, targets, owner, name, **flags):
        """One constraint node over targets [(node, weight or None)]; returns its name."""
        flags.update(maintainOffset=True, name=name)
        commands.append((kind, tuple(t for t, _ in targets) + (owner,), flags))
        for i, (target, weight) in enumerate(targets):
            if weight is not None:
                drive(weight, "%s.%sW%d" % (name, _short(target), i))
        return name

    def rest(constraint, joint_id, translate):
        # Where the joint goes when all the weights are 0: its bind pose (jointOrient holds the
        # bind rotation, so rotate is 0).
        commands.append(("setAttr", (constraint + ".enableRestPosition", True), {}))
        if translate:
            t = [float(x) * unit for x in (joints[joint_id].get("local") or {}).get("translation", [0, 0, 0])]
            commands.append(("setAttr", (constraint + ".restTranslate",) + tuple(t), {"type": "double3"}))
        commands.append(("setAttr", (constraint + ".restRotate", 0.0, 0.0, 0.0), {"type": "double3"}))

    # What moves each joint, in the order the controls name them.
    moved, turned, order, iks, spaces = {}, {}, [], [], []
    for c in data.get("controls") or []:
        for k in c.get("constraints") or []:
            weight = k.get("weight")
            if k["kind"] == "ik":
                iks.append((c, k))
            elif k["kind"] == "orient" and not k.get("joints"):
                spaces.append((c, k))
            if k["kind"] == "ik":
                continue
            for j in k.get("joints") or []:
                if j not in order:
                    order.append(j)
                if k["kind"] == "fk":
                    moved.setdefault(j, []).append((c["name"], weight))
                turned.setdefault(j, []).append((c["name"], weight))
    for j in order:
        node, move, turn = nodes[j], moved.get(j, []), turned.get(j, [])
        weighted = any(w is not None for _, w in turn)
        if move == turn:
            con = constrain("parentConstraint", move, node, _short(node) + "_parentConstraint")
            if weighted:
                rest(con, j, True)
            continue
        if move:
            con = constrain("parentConstraint", move, node, _short(node) + "_parentConstraint",
                            skipRotate=list(_XYZ))
            if any(w is not None for _, w in move):
                rest(con, j, True)
        con = constrain("orientConstraint", turn, node, _short(node) + "_orientConstraint")
        if weighted:
            rest(con, j, False)

    for c, k in iks:
        handle = c["name"] + "_ikHandle"
        commands.append(("ikHandle", (), {"name": handle, "startJoint": nodes[k["joints"][0]],
                                          "endEffector": nodes[k["tip"]], "solver": "ikRPsolver"}))
        commands.append(("parent", (handle, c["name"]), {}))
        commands.append(("setAttr", (handle + ".visibility", False), {}))
        if k.get("pole"):
            commands.append(("poleVectorConstraint", (k["pole"], handle),
                             {"name": handle + "_poleVectorConstraint"}))
        if k.get("weight") is not None:
            drive(k["weight"], handle + ".ikBlend")

    for c, k in spaces:
        group, target, weight = c["name"] + "_grp", k["target"], k.get("weight")
        target = target.get("control") or nodes[target["joint"]]
        parent = c.get("parent") or {}
        parent = parent.get("control") or (nodes[parent["joint"]] if "joint" in parent else None)
        if weight is None:
            constrain("orientConstraint", [(target, None)], group, c["name"] + "_space_orientConstraint")
        elif parent is None:
            # No parent space to blend with: the world at rest, the group's rest rotation.
            con = constrain("orientConstraint", [(target, weight)], group, c["name"] + "_space_orientConstraint")
            commands.append(("setAttr", (con + ".enableRestPosition", True), {}))
            commands.append(("setAttr", (con + ".restRotate",)
                             + tuple(quaternion_to_euler_xyz(c["orientation"])), {"type": "double3"}))
        else:
            other = dict(weight, on=0 if int(weight.get("on", 1)) else 1)
            constrain("parentConstraint", [(parent, other), (target, weight)], group,
                      c["name"] + "_space_parentConstraint", skipTranslate=list(_XYZ))

    axis = "XYZ"[_axis_index(data.get("axes"))]
    for d in data.get("drivers") or []:
        node, source, w = nodes[d["joint"]], nodes[d["source"]], float(d["weight"])
        if d["kind"] == "twist":
            md = _short(node) + "_twist"
            commands.append(("createNode", ("multiplyDivide",), {"name": md}))
            commands.append(("connectAttr", ("%s.rotate%s" % (source, axis), md + ".input1X"), {}))
            commands.append(("setAttr", (md + ".input2X", w), {}))
            commands.append(("connectAttr", (md + ".outputX", "%s.rotate%s" % (node, axis)), {"force": True}))
        else:
            parent = joints[d["joint"]].get("parent")
            if parent is None:
                raise AutorigError("driver of %s: a root joint cannot take a share of a turn" % d["joint"])
            con = _short(node) + "_parentConstraint"
            constrain("parentConstraint", [(source, None), (nodes[parent], None)], node, con,
                      skipTranslate=list(_XYZ))
            commands.append(("setAttr", ("%s.%sW0" % (con, _short(source)), w), {}))
            commands.append(("setAttr", ("%s.%sW1" % (con, _short(nodes[parent])), 1.0 - w), {}))
    return commands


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
                  mode="auto", skeleton_data=None):
    """Runs ``autorig rig ... --mode MODE`` on the mesh; returns (weights, skeleton joints, joint names, summary
    text, report): the weights and names from the deformerWeights XML it writes
    (read_deformer_weights), the skeleton as read_skeleton_json gives it, what autorig printed, and
    the report file's content. Files go to a temporary folder (or `work_dir`, kept
    for inspection). A dict given as `skeleton_data` receives the whole skeleton file (its
    controls too). A failure raises AutorigError with the CLI's message (without its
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
        if skeleton_data is not None:
            skeleton_data.update(_load(skeleton_path))
        weights, names = read_deformer_weights(weights_path, skeleton)
        if weights["vertex_count"] != len(points):
            raise AutorigError("autorig returned weights for %d vertices, the mesh has %d"
                               % (weights["vertex_count"], len(points)))
        return weights, skeleton, names, run.stdout + run.stderr, _load(report_path)
    finally:
        if own_dir:
            shutil.rmtree(folder, ignore_errors=True)


def skin_with_module(autorig_module, points, face_counts, face_connects, rig, guides=None,
                     strategy=None, review_threshold=None, overrides=None, name=None, mode="auto",
                     skeleton_data=None):
    """The same through the ``autorig`` Python module: ``load_rig(rig, guides)``, then
    ``rigid_skin(points, face_connects, rig, face_sizes=face_counts, mode=mode, ...)`` in Maya's
    vertex order.
    Returns (weights, skeleton joints, joint names, summary text, report): the result's weights(),
    skeleton() and report() are the CLI's JSON documents, the names the module's maya_node_names,
    and the summary the result's summary() with the CLI's warnings for overrides that matched no
    shell. ``name`` names the mesh in messages and the report. A dict given as `skeleton_data`
    receives the whole skeleton document (its controls too)."""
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
    if skeleton_data is not None:
        skeleton_data.update(_load(result.skeleton()))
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


def _run_commands(cmds, commands, names):
    """Runs (command, args, kwargs) tuples on cmds. `names` maps the plans' node names to Maya's
    (the joints to start with); every node a command creates under name=N is added, with the name
    Maya gave it, and a constraint's weight attributes (Maya's aliases, by target order)."""

    def resolve(value):
        if isinstance(value, (list, tuple)):
            return type(value)(resolve(v) for v in value)
        if not isinstance(value, str):
            return value
        if value in names:
            return names[value]
        node, dot, attribute = value.partition(".")
        if dot and node in names:
            return names.get(value, names[node] + "." + attribute)
        return value

    for command, args, kwargs in commands:
        planned = kwargs.get("name")
        kwargs = dict(kwargs)
        for key in ("startJoint", "endEffector"):
            if key in kwargs:
                kwargs[key] = resolve(kwargs[key])
        result = getattr(cmds, command)(*resolve(args), **kwargs)
        if planned is None:
            continue
        created = result[0] if isinstance(result, (list, tuple)) else result
        names[planned] = created
        if command == "curve":
            # The shape cmds.curve makes is named by Maya; name it after the control.
            shape = cmds.listRelatives(created, shapes=True, path=True)[0]
            names[planned + "Shape"] = cmds.rename(shape, _short(created) + "Shape")
        elif command.endswith("Constraint") and command != "poleVectorConstraint":
            aliases = getattr(cmds, command)(created, query=True, weightAliasList=True)
            for i, (target, alias) in enumerate(zip(args[:-1], aliases)):
                names["%s.%sW%d" % (planned, _short(target), i)] = created + "." + alias


def build_controls(skeleton_or_path, joint_names=None):
    """Builds the skeleton file's control rig on joints that already exist (create_joints'): each
    control a NURBS curve (cmds.curve) in an offset group "<control>_grp" that holds its rest
    transform, its shape coloured (overrideRGBColors), under its parent control or joint, with its
    attributes (addAttr); then the constraints, IK handles, switches and drivers of
    constraint_plan(). joint_names: {joint id: node} (rig_selected's "joints"), or the Maya names
    in the file's joint order, or None for autorig's own names (see _joint_nodes). Returns the
    controls' Maya names, in the order made."""
    cmds, om, _ = _maya()
    data = _skeleton_data(skeleton_or_path)
    nodes = _joint_nodes(data, joint_names)
    for joint_id, node in nodes.items():
        if not cmds.objExists(node):
            raise AutorigError("joint %s: no node %s in the scene (create the joints first)" % (joint_id, node))
    unit = om.MDistance.internalToUI(1.0)  # as create_joints: scene UI units per internal unit
    plan = control_plan(data, unit, nodes)
    commands = control_commands(plan) + constraint_plan(data, nodes, unit)
    names = dict((n, n) for n in nodes.values())
    _run_commands(cmds, commands, names)
    return [names[c["name"]] for c in plan]


def rig_selected(rig, guides=None, strategy=None, review_threshold=None, overrides=None,
                 deformer="skinCluster1", autorig_cli=None, use_module=None, work_dir=None,
                 mode="auto", controls=False):
    """Skins the selected mesh to `rig` (a template, or a skeleton file from ``autorig build``).
    mode: "auto", "rigid" or "smooth" (autorig's --mode, see above).
    use_module: True to require the Python module, False for the CLI, None for the module when it
    imports. controls: True to build the skeleton's control rig on the new joints too
    (build_controls), when it has a "controls" section. Prints autorig's summary (counts, strategy, the shells flagged for review) and
    returns a dict with the skinCluster, the joints ({id: node}), the controls (their names, []
    without controls), that summary and the report (``report["flagged"]`` lists the flagged
    shells, ``report["shells"]`` every shell)."""
    cmds, _, _ = _maya()
    shape = selected_mesh()
    points, counts, connects = mesh_points_and_faces(shape)
    module = None if use_module is False else _import_autorig()
    data = {}  # the whole skeleton file, for its controls
    if use_module and module is None:
        raise AutorigError("the autorig Python module is not importable in this Python")
    if module is not None:
        weights, skeleton, names, summary, report = skin_with_module(
            module, points, counts, connects, rig, guides, strategy, review_threshold, overrides,
            name=shape.fullPathName(), mode=mode, skeleton_data=data)
    else:
        weights, skeleton, names, summary, report = skin_with_cli(
            points, counts, connects, rig, guides, strategy, review_threshold, overrides, autorig_cli,
            work_dir, mode=mode, skeleton_data=data)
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
        made = []
        if controls and data.get("controls"):
            made = build_controls(data, joints)
    finally:
        cmds.undoInfo(closeChunk=True)
    if summary:
        print(summary.rstrip("\n"))
    return {"skin_cluster": skin, "joints": joints, "controls": made, "summary": summary,
            "report": report}
