"""The fake scene shared by maya.cmds and maya.api (see maya/__init__.py)."""


class Node(object):
    def __init__(self, name, kind, parent=None, **data):
        self.name, self.kind, self.parent, self.data = name, kind, parent, data

    @property
    def path(self):
        return (self.parent.path if self.parent else "") + "|" + self.name


class Scene(object):
    def __init__(self):
        self.nodes = []
        self.selection = []
        self.calls = []

    def find(self, name):
        """A node by full path or by unique short name; KeyError otherwise."""
        matches = [n for n in self.nodes if n.path == name or n.name == name]
        if len(matches) != 1:
            raise KeyError("no unique node %r (%d matches)" % (name, len(matches)))
        return matches[0]

    def unique_name(self, wanted):
        names = set(n.name for n in self.nodes)
        if wanted not in names:
            return wanted
        base = wanted.rstrip("0123456789")
        i = 1
        while base + str(i) in names:
            i += 1
        return base + str(i)

    def add(self, name, kind, parent=None, **data):
        node = Node(self.unique_name(name), kind, parent, **data)
        self.nodes.append(node)
        return node

    def children(self, node):
        return [n for n in self.nodes if n.parent is node]


scene = Scene()
calls = scene.calls


def reset(points, face_counts, face_connects, mesh_name="body", influence_order=None,
          index_of=None):
    """A new scene holding one selected mesh. influence_order(names) -> names and
    index_of(position, count) -> logical index decide how a new skinCluster orders and numbers its
    influences (Maya's order is its own; the bridge must ask, not assume)."""
    global scene, calls
    scene = Scene()
    calls = scene.calls
    transform = scene.add(mesh_name, "transform")
    scene.add(mesh_name + "Shape", "mesh", transform, points=[tuple(p) for p in points],
              counts=list(face_counts), connects=list(face_connects))
    scene.selection = [transform]
    scene.influence_order = influence_order or (lambda names: list(names))
    scene.index_of = index_of or (lambda position, count: position)
    return scene
