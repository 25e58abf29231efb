"""Fake maya.api.OpenMayaAnim: MFnSkinCluster over the fake scene's skinClusters."""
from maya import _scene
from maya.api import OpenMaya as om


class MFnSkinCluster(object):
    def __init__(self, obj):
        if obj.node is None or obj.node.kind != "skinCluster":
            raise RuntimeError("MFnSkinCluster on a node that is not a skinCluster")
        self.node = obj.node

    def influenceObjects(self):
        return [om.MDagPath(n) for n in self.node.data["influences"]]

    def indexForInfluenceObject(self, path):
        influences = self.node.data["influences"]
        if path.node not in influences:
            raise RuntimeError(path.fullPathName() + " is not an influence")
        return self.node.data["indices"][influences.index(path.node)]

    def setWeights(self, shape, components, influences, weights, normalize=True, returnOldWeights=False):
        if shape.node is not self.node.data["shape"]:
            raise RuntimeError("setWeights on a shape this skinCluster does not deform")
        if components.kind != om.MFn.kMeshVertComponent:
            raise RuntimeError("setWeights needs mesh vertex components")
        if not isinstance(influences, om.MIntArray) or not isinstance(weights, om.MDoubleArray):
            raise TypeError("setWeights takes an MIntArray and an MDoubleArray")
        valid = set(self.node.data["indices"])
        if any(i not in valid for i in influences):
            raise RuntimeError("unknown influence index")
        if len(weights) != len(components.elements) * len(influences):
            raise RuntimeError("setWeights: %d weights for %d components x %d influences"
                               % (len(weights), len(components.elements), len(influences)))
        _scene.scene.calls.append(("MFnSkinCluster.setWeights", self.node.name, shape.fullPathName(),
                                   list(components.elements), list(influences), list(weights),
                                   bool(normalize)))
        return self
