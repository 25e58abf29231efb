"""rig_selected() through the CLI against a fake `maya` package (tests/bridges/maya/fake_maya,
recording every call), on a real autorig run. It shows what the bridge asks of Maya: the mesh read
once in Maya's order, the joints created parents first at the skeleton's positions, one
skinCluster over every joint, and one setWeights call whose vertex-count x influence-count values
equal the CLI's own weights, in the skinCluster's influence order (which the fake makes differ
from the skeleton's on purpose). The path through the `autorig` Python module is
test_module.py's. Real Maya is not involved."""
import json
import os
import sys
import unittest

import support

support.use_fake_maya()
import autorig_maya as am  # noqa: E402
from maya import _scene  # noqa: E402


def reversed_order(paths):
    return list(reversed(paths))


def sparse_index(position, count):
    return 3 * position + 2  # logical indices that are not 0..J-1


class CliPath(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        support.need_cli(cls)

    def setUp(self):
        self.dir = support.fresh_dir(self)
        self.points, self.counts, self.connects = support.boxes_mesh()
        _scene.reset(self.points, self.counts, self.connects, influence_order=reversed_order,
                     index_of=sparse_index)
        # The reference: the CLI run by the test itself on its own OBJ of the same mesh.
        obj = os.path.join(self.dir, "reference.obj")
        support.write_reference_obj(obj, self.points, self.counts, self.connects)
        support.run_cli(["skin", "--rig", support.TEMPLATE, "--guides", support.GUIDES, "--mesh", obj,
                         "-o", os.path.join(self.dir, "reference.json")], self.dir)
        with open(os.path.join(self.dir, "reference.json")) as f:
            self.reference = json.load(f)
        self.result = am.rig_selected(support.TEMPLATE, guides=support.GUIDES, use_module=False,
                                      autorig_cli=support.CLI, work_dir=os.path.join(self.dir, "bridge"))
        self.calls = _scene.scene.calls

    def calls_named(self, name):
        return [c for c in self.calls if c[0] == name]

    def test_reads_the_mesh_once_in_world_space(self):
        self.assertEqual(self.calls_named("MFnMesh.getPoints"), [("MFnMesh.getPoints", "kWorld")])
        self.assertEqual(len(self.calls_named("MFnMesh.getVertices")), 1)

    def test_the_obj_handed_to_autorig_is_in_mayas_order(self):
        with open(os.path.join(self.dir, "bridge", "mesh.obj")) as f:
            vertices = [tuple(float(c) for c in l.split()[1:]) for l in f if l.startswith("v ")]
        self.assertEqual(vertices, [tuple(p) for p in self.points])

    def test_joints_parents_first_at_the_skeletons_positions(self):
        skeleton = am.read_skeleton_json(os.path.join(self.dir, "bridge", "mesh.skeleton.json"))
        joints = [n for n in _scene.scene.nodes if n.kind == "joint"]
        self.assertEqual(len(joints), len(skeleton))
        self.assertEqual(len(self.calls_named("cmds.joint")), len(skeleton))
        created_at = {n.name: i for i, n in enumerate(joints)}
        _, xml_names = am.read_deformer_weights(os.path.join(self.dir, "bridge", "mesh.weights.xml"), skeleton)
        names = dict(zip([j["id"] for j in skeleton], xml_names))
        for j in skeleton:
            node = _scene.scene.find(names[j["id"]])
            self.assertEqual(self.result["joints"][j["id"]], node.path)
            for got, want in zip(node.data["position"], j["position"]):
                self.assertAlmostEqual(got, want, places=9)
            if j["parent"] is None:
                self.assertIsNone(node.parent, j["id"])
            else:
                self.assertEqual(node.parent.name, names[j["parent"]], j["id"])
                self.assertLess(created_at[node.parent.name], created_at[node.name])

    def test_joint_positions_are_in_the_scenes_unit(self):
        from maya.api import OpenMaya
        OpenMaya.MDistance.ui_per_cm = 0.01  # a scene in metres
        self.addCleanup(setattr, OpenMaya.MDistance, "ui_per_cm", 1.0)
        _scene.reset(self.points, self.counts, self.connects)
        result = am.rig_selected(support.TEMPLATE, guides=support.GUIDES, use_module=False,
                                 autorig_cli=support.CLI)
        skeleton = am.read_skeleton_json(os.path.join(self.dir, "bridge", "mesh.skeleton.json"))
        for j in skeleton:
            node = _scene.scene.find(result["joints"][j["id"]])
            for got, want in zip(node.data["position"], j["position"]):
                self.assertAlmostEqual(got, want * 0.01, places=9)

    def test_everything_in_one_undo_chunk(self):
        undo = [i for i, c in enumerate(self.calls) if c[0] == "cmds.undoInfo"]
        self.assertEqual(len(undo), 2)
        self.assertEqual(self.calls[undo[0]][1], {"openChunk": True, "chunkName": "autorig_maya.rig_selected"})
        self.assertEqual(self.calls[undo[1]][1], {"closeChunk": True})
        inside = [c[0] for c in self.calls[undo[0]:undo[1]]]
        self.assertIn("cmds.joint", inside)
        self.assertIn("MFnSkinCluster.setWeights", inside)
        self.assertEqual(getattr(_scene.scene, "undo_depth", 0), 0)

    def test_one_skin_cluster_over_every_joint(self):
        skins = self.calls_named("cmds.skinCluster")
        self.assertEqual(len(skins), 1)
        objects = skins[0][1][0]
        joints = [n.path for n in _scene.scene.nodes if n.kind == "joint"]
        self.assertEqual(sorted(objects[:-1]), sorted(joints))
        self.assertEqual(objects[-1], "|body|bodyShape")
        self.assertEqual(self.result["skin_cluster"], "skinCluster1")

    def test_one_set_weights_call_with_the_clis_weights(self):
        sets = self.calls_named("MFnSkinCluster.setWeights")
        self.assertEqual(len(sets), 1, "all weights in one call")
        _, skin, shape, components, influences, values, normalize = sets[0]
        n, skin_node = len(self.points), _scene.scene.find(skin)
        influence_nodes = skin_node.data["influences"]
        count = len(influence_nodes)
        self.assertEqual(shape, "|body|bodyShape")
        self.assertEqual(components, list(range(n)))
        self.assertEqual(influences, [sparse_index(k, count) for k in range(count)])
        self.assertEqual(len(values), n * count)
        self.assertFalse(normalize)
        # Value [v * J + k] is vertex v's weight on influence k, in the skinCluster's order.
        id_of = {path: joint_id for joint_id, path in self.result["joints"].items()}
        expected = {}
        for entry in self.reference["joints"]:
            for v, w in zip(entry["vertices"], entry["weights"]):
                expected[(v, entry["joint"])] = w
        self.assertEqual(len(expected), n, "the CLI puts each vertex on one joint")
        for v in range(n):
            for k, node in enumerate(influence_nodes):
                self.assertEqual(values[v * count + k], expected.get((v, id_of[node.path]), 0.0),
                                 "vertex %d, influence %s" % (v, node.name))
            self.assertAlmostEqual(sum(values[v * count:(v + 1) * count]), 1.0, places=12)


class ModeThroughTheCli(unittest.TestCase):
    """mode= on the CLI path, on a tube round Brachur's spine: smooth gives a vertex a weight on each
    of its joints, and the one setWeights call holds them all (the CLI's own weights, to the
    deformerWeights file's 6 decimals), not only each vertex's heaviest."""

    @classmethod
    def setUpClass(cls):
        support.need_cli(cls)

    def setUp(self):
        self.dir = support.fresh_dir(self)
        self.mesh = support.spine_tube_mesh()

    def run_bridge(self, **options):
        _scene.reset(*self.mesh, influence_order=reversed_order, index_of=sparse_index)
        result = am.rig_selected(support.TEMPLATE, guides=support.GUIDES, use_module=False,
                                 autorig_cli=support.CLI, work_dir=os.path.join(self.dir, "bridge"),
                                 **options)
        sets = [c for c in _scene.scene.calls if c[0] == "MFnSkinCluster.setWeights"]
        self.assertEqual(len(sets), 1, "all weights in one call")
        skin_node = _scene.scene.find(sets[0][1])
        id_of = {path: joint_id for joint_id, path in result["joints"].items()}
        ids = [id_of[node.path] for node in skin_node.data["influences"]]
        values, count = sets[0][5], len(ids)
        # Per vertex, {joint id: weight} of what was set.
        rows = [{ids[k]: values[v * count + k] for k in range(count) if values[v * count + k] != 0.0}
                for v in range(len(self.mesh[0]))]
        return result, rows

    def reference(self, mode):
        """The CLI's own weights (its .json) for the same mesh: per vertex, {joint id: weight}."""
        obj = os.path.join(self.dir, "reference.obj")
        support.write_reference_obj(obj, *self.mesh)
        out = os.path.join(self.dir, "reference.json")
        support.run_cli(["skin", "--rig", support.TEMPLATE, "--guides", support.GUIDES, "--mesh", obj,
                         "-o", out, "--mode", mode], self.dir)
        with open(out) as f:
            data = json.load(f)
        rows = [{} for _ in range(data["vertex_count"])]
        for entry in data["joints"]:
            for v, w in zip(entry["vertices"], entry["weights"]):
                rows[v][entry["joint"]] = w
        return rows

    def test_smooth_sets_every_influence_of_every_vertex(self):
        result, rows = self.run_bridge(mode="smooth")
        shells = result["report"]["shells"]
        self.assertEqual([s["treatment"] for s in shells], ["smooth"])
        self.assertTrue(shells[0]["treatment_reason"].startswith("smooth (--mode smooth)"))
        self.assertIn("1 shell smooth", result["summary"])
        reference = self.reference("smooth")
        blended = sum(1 for row in reference if len(row) > 1)
        self.assertGreater(blended, len(reference) // 2, "the test needs a blended tube")
        for v, (row, want) in enumerate(zip(rows, reference)):
            self.assertEqual(sorted(row), sorted(want), "vertex %d: the joints set" % v)
            # The file keeps 6 decimals (each weight within 5e-7) and the bridge renormalises the
            # row (at most 4 influences: its sum within 2e-6 of 1), so a weight is within 2.5e-6.
            for joint_id, w in want.items():
                self.assertAlmostEqual(row[joint_id], w, delta=2.5e-6, msg="vertex %d, %s" % (v, joint_id))
            self.assertAlmostEqual(sum(row.values()), 1.0, delta=5e-6, msg="vertex %d" % v)

    def test_rigid_sets_one_joint_per_vertex(self):
        result, rows = self.run_bridge(mode="rigid")
        self.assertEqual([s["treatment"] for s in result["report"]["shells"]], ["rigid"])
        self.assertEqual([list(row.values()) for row in rows], [[1.0]] * len(rows))
        self.assertEqual(rows, self.reference("rigid"))

    def test_auto_is_the_default(self):
        result, rows = self.run_bridge()
        reason = result["report"]["shells"][0]["treatment_reason"]
        self.assertNotIn("--mode", reason)
        auto, auto_rows = self.run_bridge(mode="auto")
        self.assertEqual(auto["report"], result["report"])
        self.assertEqual(auto_rows, rows)


class Selection(unittest.TestCase):
    def test_needs_exactly_one_mesh(self):
        points, counts, connects = support.boxes_mesh()
        _scene.reset(points, counts, connects)
        _scene.scene.selection = []
        with self.assertRaises(am.AutorigError):
            am.rig_selected(support.TEMPLATE, use_module=False, autorig_cli=support.CLI)

    def test_use_module_needs_the_module(self):
        points, counts, connects = support.boxes_mesh()
        _scene.reset(points, counts, connects)
        saved = sys.modules.get("autorig")
        sys.modules["autorig"] = None  # `import autorig` raises ImportError
        self.addCleanup(sys.modules.pop, "autorig", None)
        if saved is not None:
            self.addCleanup(sys.modules.__setitem__, "autorig", saved)
        with self.assertRaises(am.AutorigError) as e:
            am.rig_selected(support.TEMPLATE, use_module=True)
        self.assertIn("not importable", str(e.exception))
        self.assertEqual(_scene.scene.calls[-1][0], "MFnMesh.getVertices", "nothing done after")


if __name__ == "__main__":
    unittest.main()
