"""Fake maya.cmds: select, ls, joint, skinCluster, undoInfo, and the commands build_controls uses
(curve, group, xform, parent, constraints, ikHandle, addAttr, setAttr, connectAttr, createNode ...;
see maya/__init__.py)."""
from maya import _scene


def _s():
    return _scene.scene


def select(*objects, **flags):
    _s().calls.append(("cmds.select", objects, dict(flags)))
    if flags.get("clear"):
        _s().selection = []
        return
    nodes = [_s().find(o) for o in objects]
    if flags.get("replace", True):
        _s().selection = nodes
    else:
        _s().selection += nodes


def ls(*objects, **flags):
    if flags.get("selection"):
        nodes = list(_s().selection)
    else:
        nodes = [_s().find(o) for o in objects]
    return [n.path if flags.get("long") else n.name for n in nodes]


def joint(**flags):
    _s().calls.append(("cmds.joint", dict(flags)))
    allowed = {"name", "position", "absolute", "orientation"}
    if set(flags) - allowed:
        raise TypeError("fake cmds.joint: unexpected flags %s" % sorted(set(flags) - allowed))
    if not flags.get("absolute"):
        raise ValueError("the bridge should give world positions (absolute=True)")
    parent = None
    selected = [n for n in _s().selection if n.kind == "joint"]
    if len(selected) > 1:
        raise RuntimeError("cmds.joint with several joints selected")
    if selected:
        parent = selected[0]
    position = tuple(float(c) for c in flags["position"])
    orient = tuple(float(c) for c in flags.get("orientation", (0, 0, 0)))
    node = _s().add(flags["name"], "joint", parent, position=position, orient=orient)
    _s().selection = [node]  # as Maya does: the new joint becomes the selection
    return node.name


def skinCluster(*objects, **flags):
    _s().calls.append(("cmds.skinCluster", objects, dict(flags)))
    items = []
    for o in objects:
        items += list(o) if isinstance(o, (list, tuple)) else [o]
    nodes = [_s().find(i) for i in items]
    joints = [n for n in nodes if n.kind == "joint"]
    shapes = [n for n in nodes if n.kind == "mesh"] + [
        c for n in nodes if n.kind == "transform" for c in _s().children(n) if c.kind == "mesh"]
    if len(shapes) != 1 or not joints:
        raise RuntimeError("fake skinCluster: needs joints and one mesh")
    if not flags.get("toSelectedBones"):
        raise RuntimeError("the bridge should bind to exactly the joints it lists (toSelectedBones)")
    order = _s().influence_order([j.path for j in joints])
    skin = _s().add(flags.get("name", "skinCluster1"), "skinCluster", None, shape=shapes[0],
                    influences=[_s().find(p) for p in order],
                    indices=[_s().index_of(k, len(order)) for k in range(len(order))])
    return [skin.name]


def undoInfo(**flags):
    _s().calls.append(("cmds.undoInfo", dict(flags)))
    depth = getattr(_s(), "undo_depth", 0)
    if flags.get("openChunk"):
        _s().undo_depth = depth + 1
    elif flags.get("closeChunk"):
        if depth == 0:
            raise RuntimeError("closeChunk without openChunk")
        _s().undo_depth = depth - 1


# ---- what build_controls uses: curves, groups, constraints, IK handles, utility nodes ----------
# Each records its call as ("cmds.NAME", args, flags) and checks that the nodes it is given
# exist; attribute names are checked only where the fake knows them (dynamic attributes from
# addAttr, constraint weight aliases, a few built-in ones).

_KNOWN_ATTRIBUTES = {
    "transform": {"visibility", "rotateX", "rotateY", "rotateZ"},
    "joint": {"rotateX", "rotateY", "rotateZ"},
    "nurbsCurve": {"overrideEnabled", "overrideRGBColors", "overrideColorRGB"},
    "ikHandle": {"visibility", "ikBlend"},
    "reverse": {"inputX", "outputX"},
    "multiplyDivide": {"input1X", "input2X", "outputX"},
    "parentConstraint": {"enableRestPosition", "restTranslate", "restRotate"},
    "orientConstraint": {"enableRestPosition", "restRotate"},
}


def _record(name, args, flags):
    _s().calls.append(("cmds." + name, tuple(args), dict(flags)))


def _plug(text):
    """The node and attribute of "node.attribute"; KeyError for an unknown node or attribute."""
    node_name, _, attribute = text.partition(".")
    node = _s().find(node_name)
    known = _KNOWN_ATTRIBUTES.get(node.kind, set()) | set(node.data.get("attributes", {}))
    if attribute not in known:
        raise KeyError("fake maya: %s has no attribute %r" % (node.path, attribute))
    return node, attribute


def objExists(name):
    try:
        _s().find(name)
        return True
    except KeyError:
        return False


def group(*objects, **flags):
    _record("group", objects, flags)
    if objects or not flags.get("empty"):
        raise RuntimeError("fake cmds.group: only empty groups")
    return _s().add(flags.get("name", "group1"), "transform", None, attributes={}).name


def xform(node, **flags):
    _record("xform", (node,), flags)
    n = _s().find(node)
    if not flags.get("worldSpace"):
        raise ValueError("the bridge should place offset groups in world space")
    n.data["world_translate"] = tuple(flags.get("translation", (0, 0, 0)))
    n.data["world_rotate"] = tuple(flags.get("rotation", (0, 0, 0)))


def curve(**flags):
    _record("curve", (), flags)
    points, knots, degree = flags["point"], flags["knot"], flags["degree"]
    if len(knots) != len(points) + degree - 1:
        raise RuntimeError("fake cmds.curve: %d knots for %d points of degree %d"
                           % (len(knots), len(points), degree))
    if flags.get("periodic") and list(points[-degree:]) != list(points[:degree]):
        raise RuntimeError("fake cmds.curve: a periodic curve repeats its first degree points")
    transform = _s().add(flags.get("name", "curve1"), "transform", None, attributes={})
    _s().add("curveShape1", "nurbsCurve", transform, points=list(points))
    return transform.name


def listRelatives(node, **flags):
    n = _s().find(node)
    children = _s().children(n)
    if flags.get("shapes"):
        children = [c for c in children if c.kind in ("mesh", "nurbsCurve")]
    return [c.path if flags.get("path") or flags.get("fullPath") else c.name for c in children]


def rename(node, new_name):
    _record("rename", (node, new_name), {})
    n = _s().find(node)
    n.name = _s().unique_name(new_name)
    return n.name


def parent(child, new_parent=None, **flags):
    _record("parent", (child, new_parent), flags)
    c, p = _s().find(child), _s().find(new_parent)
    ancestor = p
    while ancestor is not None:
        if ancestor is c:
            raise RuntimeError("fake cmds.parent: %s under its own descendant" % child)
        ancestor = ancestor.parent
    c.parent = p
    c.data["parented_relative"] = bool(flags.get("relative"))
    return [c.name]


def setAttr(plug, *values, **flags):
    _record("setAttr", (plug,) + values, flags)
    node, attribute = _plug(plug)
    node.data.setdefault("values", {})[attribute] = values[0] if len(values) == 1 else tuple(values)


def addAttr(node, **flags):
    _record("addAttr", (node,), flags)
    n = _s().find(node)
    attributes = n.data.setdefault("attributes", {})
    if flags["longName"] in attributes:
        raise RuntimeError("fake cmds.addAttr: %s already has %s" % (node, flags["longName"]))
    attributes[flags["longName"]] = dict(flags)


def connectAttr(source, destination, **flags):
    _record("connectAttr", (source, destination), flags)
    _plug(source)
    node, attribute = _plug(destination)
    incoming = node.data.setdefault("incoming", {})
    if attribute in incoming and not flags.get("force"):
        raise RuntimeError("fake cmds.connectAttr: %s is already connected" % destination)
    incoming[attribute] = source


def createNode(kind, **flags):
    _record("createNode", (kind,), flags)
    return _s().add(flags.get("name", kind + "1"), kind, None, attributes={}).name


def _constraint(kind, objects, flags):
    if flags.get("query"):
        node = _s().find(objects[0])
        return list(node.data["aliases"])
    _record(kind, objects, flags)
    if len(objects) < 2:
        raise RuntimeError("fake cmds.%s: needs a target and an object" % kind)
    targets, owner = [_s().find(o) for o in objects[:-1]], _s().find(objects[-1])
    aliases = ["%sW%d" % (t.name, i) for i, t in enumerate(targets)]
    node = _s().add(flags.get("name", owner.name + "_" + kind + "1"), kind, owner,
                    attributes=dict((a, {}) for a in aliases), aliases=aliases,
                    targets=targets, owner=owner)
    return [node.name]


def parentConstraint(*objects, **flags):
    return _constraint("parentConstraint", objects, flags)


def orientConstraint(*objects, **flags):
    return _constraint("orientConstraint", objects, flags)


def poleVectorConstraint(*objects, **flags):
    if len(objects) != 2 or _s().find(objects[1]).kind != "ikHandle":
        raise RuntimeError("fake cmds.poleVectorConstraint: a pole and an ikHandle")
    return _constraint("poleVectorConstraint", objects, flags)


def ikHandle(**flags):
    _record("ikHandle", (), flags)
    start, end = _s().find(flags["startJoint"]), _s().find(flags["endEffector"])
    ancestor = end.parent
    while ancestor is not None and ancestor is not start:
        ancestor = ancestor.parent
    if ancestor is None:
        raise RuntimeError("fake cmds.ikHandle: %s is not below %s" % (end.path, start.path))
    handle = _s().add(flags.get("name", "ikHandle1"), "ikHandle", None, attributes={},
                      start=start, end=end, solver=flags.get("solver"))
    effector = _s().add("effector1", "ikEffector", end.parent)
    return [handle.name, effector.name]
