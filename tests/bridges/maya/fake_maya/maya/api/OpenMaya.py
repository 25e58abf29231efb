"""Fake maya.api.OpenMaya: the selection, DAG paths, MFnMesh, components, arrays."""
from maya import _scene


class MIntArray(list):
    def __init__(self, values=()):
        values = list(values)
        for v in values:
            if not isinstance(v, int):
                raise TypeError("MIntArray takes ints, got %r" % type(v).__name__)
        list.__init__(self, values)


class MDoubleArray(list):
    def __init__(self, values=()):
        list.__init__(self, [float(v) for v in values])


class MFn(object):
    kMesh = "kMesh"
    kMeshVertComponent = "kMeshVertComponent"
    kJoint = "kJoint"


class MSpace(object):
    kObject = "kObject"
    kWorld = "kWorld"


class MDistance(object):
    ui_per_cm = 1.0  # the scene's UI unit: 1.0 is centimetres, Maya's default

    @staticmethod
    def internalToUI(value):
        return value * MDistance.ui_per_cm


class MPoint(object):
    def __init__(self, x, y, z):
        self.x, self.y, self.z = x, y, z


class MObject(object):
    def __init__(self, node=None, kind=None):
        self.node, self.kind = node, kind


class MDagPath(object):
    def __init__(self, node):
        self.node = node

    def extendToShape(self):
        if self.node.kind == "transform":
            shapes = [c for c in _scene.scene.children(self.node) if c.kind == "mesh"]
            if len(shapes) != 1:
                raise RuntimeError("no unique shape under " + self.node.path)
            self.node = shapes[0]
        elif self.node.kind != "mesh":
            raise RuntimeError(self.node.path + " has no shape")
        return self

    def hasFn(self, fn):
        return {"mesh": MFn.kMesh, "joint": MFn.kJoint}.get(self.node.kind) == fn

    def fullPathName(self):
        return self.node.path

    def partialPathName(self):
        return self.node.name


class MSelectionList(object):
    def __init__(self):
        self.items = []

    def add(self, name):
        self.items.append(_scene.scene.find(name))
        return self

    def length(self):
        return len(self.items)

    def getDagPath(self, i):
        return MDagPath(self.items[i])

    def getDependNode(self, i):
        return MObject(self.items[i])


class MGlobal(object):
    @staticmethod
    def getActiveSelectionList():
        sl = MSelectionList()
        sl.items = list(_scene.scene.selection)
        return sl


class MFnMesh(object):
    def __init__(self, path):
        if path.node.kind != "mesh":
            raise RuntimeError("MFnMesh on " + path.node.path)
        self.node = path.node

    def getPoints(self, space=MSpace.kObject):
        _scene.scene.calls.append(("MFnMesh.getPoints", space))
        return [MPoint(*p) for p in self.node.data["points"]]

    def getVertices(self):
        _scene.scene.calls.append(("MFnMesh.getVertices",))
        return MIntArray(self.node.data["counts"]), MIntArray(self.node.data["connects"])

    def numVertices(self):
        return len(self.node.data["points"])


class MFnSingleIndexedComponent(object):
    def __init__(self):
        self.object = None

    def create(self, kind):
        self.object = MObject(kind=kind)
        self.object.elements = []
        return self.object

    def addElements(self, elements):
        self.object.elements += [int(e) for e in elements]
