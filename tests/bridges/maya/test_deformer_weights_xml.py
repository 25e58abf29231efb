"""`autorig skin ... -o OUT.xml` read with Python's own XML parser (xml.etree) against the structure
skinning/maya_weights.h documents: the elements and their attributes, every vertex in <shape> in
the mesh's order, one <weights> per joint in skeleton order, and the same weights as the CLI's
.json output, as the bridge's read_deformer_weights (its CLI path) reads them."""
import os
import unittest
import xml.etree.ElementTree as ET

import support
import autorig_maya as am


class DeformerWeightsXml(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        support.need_cli(cls)

    def setUp(self):
        self.dir = support.fresh_dir(self)
        self.points, self.counts, self.connects = support.boxes_mesh()
        self.mesh = os.path.join(self.dir, "body.obj")
        support.write_reference_obj(self.mesh, self.points, self.counts, self.connects)
        for out in ("body.xml", "body.json"):
            support.run_cli(["rig", support.TEMPLATE, "--guides", support.GUIDES, "--mesh", self.mesh,
                             "-o", os.path.join(self.dir, out), "--skeleton",
                             os.path.join(self.dir, "body.skeleton.json")], self.dir)
        self.root = ET.parse(os.path.join(self.dir, "body.xml")).getroot()
        self.weights = am.read_weights_json(os.path.join(self.dir, "body.json"))
        self.skeleton = am.read_skeleton_json(os.path.join(self.dir, "body.skeleton.json"))

    def test_documented_structure(self):
        root = self.root
        self.assertEqual(root.tag, "deformerWeight")
        self.assertEqual([c.tag for c in root],
                         ["headerInfo", "shape"] + ["weights"] * len(self.skeleton))
        header = root[0]
        self.assertEqual(sorted(header.attrib), ["fileName", "worldMatrix"])
        self.assertEqual(header.attrib["fileName"], self.mesh)
        self.assertEqual([float(v) for v in header.attrib["worldMatrix"].split()],
                         [1.0 if r == c else 0.0 for r in range(4) for c in range(4)])
        shape = root[1]
        n = len(self.points)
        self.assertEqual(shape.attrib, {"name": "bodyShape", "group": "0", "stride": "3",
                                        "size": str(n), "max": str(n)})
        for w in root.findall("weights"):
            self.assertEqual(sorted(w.attrib), sorted(["deformer", "source", "shape", "layer",
                                                       "defaultValue", "size", "max"]))
            self.assertEqual(w.attrib["deformer"], "skinCluster1")
            self.assertEqual(w.attrib["shape"], "bodyShape")
            self.assertEqual(w.attrib["defaultValue"], "0.000")
            points = w.findall("point")
            self.assertEqual(len(points), len(list(w)))
            self.assertEqual(w.attrib["size"], str(len(points)))
            indices = [int(p.attrib["index"]) for p in points]
            self.assertEqual(indices, sorted(set(indices)))
            self.assertEqual(w.attrib["max"], str(indices[-1] if indices else 0))

    def test_every_vertex_in_mayas_order(self):
        shape = self.root.find("shape")
        points = shape.findall("point")
        self.assertEqual([int(p.attrib["index"]) for p in points], list(range(len(self.points))))
        for p, want in zip(points, self.points):
            got = [float(c) for c in p.attrib["value"].split()]
            for g, w in zip(got, want):
                self.assertAlmostEqual(g, w, places=5)

    def test_one_weights_element_per_joint_named_like_the_bridges_joints(self):
        _, names = am.read_deformer_weights(os.path.join(self.dir, "body.xml"), self.skeleton)
        plan = am.joint_plan(self.skeleton, names)
        name_of = {p["id"]: p["name"] for p in plan}
        elements = self.root.findall("weights")
        self.assertEqual([w.attrib["source"] for w in elements], [name_of[j["id"]] for j in self.skeleton])
        self.assertEqual([w.attrib["layer"] for w in elements], [str(i) for i in range(len(self.skeleton))])
        self.assertTrue(any(len(w) == 0 for w in elements), "joints without weights are listed too")

    def test_same_weights_as_the_json(self):
        from_xml = {}
        for w in self.root.findall("weights"):
            for p in w.findall("point"):
                from_xml.setdefault(int(p.attrib["index"]), {})[w.attrib["source"]] = float(p.attrib["value"])
        weights, names = am.read_deformer_weights(os.path.join(self.dir, "body.xml"), self.skeleton)
        name_of = {p["id"]: p["name"] for p in am.joint_plan(self.skeleton, names)}
        from_json = {}
        for joint_id, per_vertex in self.weights["joints"]:
            for v, value in per_vertex.items():
                from_json.setdefault(v, {})[name_of[joint_id]] = value
        self.assertEqual(sorted(from_xml), list(range(len(self.points))))
        self.assertEqual(from_xml, from_json)
        self.assertEqual(weights, self.weights, "the bridge reads the XML as the JSON says")


if __name__ == "__main__":
    unittest.main()
