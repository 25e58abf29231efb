"""Fake maya.cmds: select, ls, joint, skinCluster, undoInfo (see maya/__init__.py)."""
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
