"""The Maya bridge's parts that need no Maya: the OBJ in Maya's vertex order, reading the CLI's
weights and skeleton files, the joint plan (parents first, with the names autorig gives),
jointOrient from a quaternion, the dense weight array in the skinCluster's influence order, and the
mode handed to autorig on both paths (a fake module and a fake CLI that record what they get).
The joint names and the summary are autorig's own (the module's maya_node_names and
SkinResult.summary, tested in tests/bridges/python and tests/skinning)."""
import json
import math
import os
import random
import unittest

import support  # noqa: F401  (puts bridges/maya on the path)
import autorig_maya as am


class WriteObj(unittest.TestCase):
    def test_keeps_mayas_vertex_order_and_faces(self):
        points, counts, connects = support.boxes_mesh()
        path = os.path.join(support.fresh_dir(self), "m.obj")
        am.write_obj(path, points, counts, connects)
        vertices, faces = [], []
        with open(path) as f:
            for line in f:
                parts = line.split()
                if parts and parts[0] == "v":
                    vertices.append(tuple(float(c) for c in parts[1:]))
                elif parts and parts[0] == "f":
                    faces.append([int(i) - 1 for i in parts[1:]])
        self.assertEqual(vertices, [tuple(p) for p in points])
        self.assertEqual([len(f) for f in faces], counts)
        self.assertEqual([v for f in faces for v in f], connects)

    def test_full_precision_coordinates(self):
        path = os.path.join(support.fresh_dir(self), "p.obj")
        am.write_obj(path, [(0.1, -123456.789, 1e-7), (1, 0, 0), (0, 1, 0)], [3], [0, 1, 2])
        with open(path) as f:
            v = [l.split()[1:] for l in f if l.startswith("v ")][0]
        self.assertEqual([float(c) for c in v], [0.1, -123456.789, 1e-7])

    def test_refuses_inconsistent_faces(self):
        path = os.path.join(support.fresh_dir(self), "bad.obj")
        with self.assertRaises(am.AutorigError):
            am.write_obj(path, [(0, 0, 0)] * 3, [3], [0, 1])
        with self.assertRaises(am.AutorigError):
            am.write_obj(path, [(0, 0, 0)] * 3, [3], [0, 1, 3])
        with self.assertRaises(am.AutorigError):
            am.write_obj(path, [(0, 0, 0)] * 3, [2], [0, 1])


WEIGHTS = {"format": "autorig-weights", "version": 1, "vertex_count": 4, "joints": [
    {"joint": "root_C", "index": 0, "vertices": [], "weights": []},
    {"joint": "a", "index": 1, "vertices": [0, 2], "weights": [1.0, 0.25]},
    {"joint": "b", "index": 2, "vertices": [1, 2, 3], "weights": [1.0, 0.75, 1.0]},
]}


class ReadCliOutputs(unittest.TestCase):
    def test_weights(self):
        w = am.read_weights_json(json.dumps(WEIGHTS))
        self.assertEqual(w["vertex_count"], 4)
        self.assertEqual(w["joints"], [("root_C", {}), ("a", {0: 1.0, 2: 0.25}), ("b", {1: 1.0, 2: 0.75, 3: 1.0})])

    def test_weights_refuses_other_files(self):
        for bad in ({"format": "autorig-skeleton"},
                    dict(WEIGHTS, joints=[{"joint": "a", "vertices": [0, 1], "weights": [1.0]}]),
                    dict(WEIGHTS, joints=[{"joint": "a", "vertices": [4], "weights": [1.0]}])):
            with self.assertRaises(am.AutorigError):
                am.read_weights_json(bad)

    def test_skeleton(self):
        data = {"format": "autorig-skeleton", "joints": [
            {"id": "root", "parent": None, "position": [0, 1, 2],
             "local": {"translation": [0, 1, 2], "rotation": [0, 0, 0, 1]}},
            {"id": "tip", "parent": "root", "position": [0, 5, 2],
             "local": {"translation": [0, 4, 0], "rotation": [0, 0, 0.7071067811865476, 0.7071067811865476]}}]}
        joints = am.read_skeleton_json(data)
        self.assertEqual([j["id"] for j in joints], ["root", "tip"])
        self.assertIsNone(joints[0]["parent"])
        self.assertEqual(joints[1]["parent"], "root")
        self.assertEqual(joints[1]["position"], [0.0, 5.0, 2.0])
        self.assertEqual(joints[1]["rotation"][2], 0.7071067811865476)
        with self.assertRaises(am.AutorigError):
            am.read_skeleton_json(WEIGHTS)


def matrix_of_quaternion(q):
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def matrix_of_euler_xyz(degrees):
    a, b, c = (math.radians(d) for d in degrees)
    rx = [[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]]
    ry = [[math.cos(b), 0, math.sin(b)], [0, 1, 0], [-math.sin(b), 0, math.cos(b)]]
    rz = [[math.cos(c), -math.sin(c), 0], [math.sin(c), math.cos(c), 0], [0, 0, 1]]

    def mul(m, n):
        return [[sum(m[i][k] * n[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    return mul(rz, mul(ry, rx))  # X first, then Y, then Z (Maya's xyz order)


class Orientation(unittest.TestCase):
    def assert_same_rotation(self, q):
        euler = am.quaternion_to_euler_xyz(q)
        got, want = matrix_of_euler_xyz(euler), matrix_of_quaternion([c / math.sqrt(sum(d * d for d in q)) for c in q])
        for i in range(3):
            for j in range(3):
                self.assertAlmostEqual(got[i][j], want[i][j], places=9, msg="%r -> %r" % (q, euler))

    def test_random_rotations(self):
        rng = random.Random(4)
        for _ in range(200):
            self.assert_same_rotation([rng.uniform(-1, 1) for _ in range(4)])

    def test_known_angles_and_gimbal_lock(self):
        s = math.sqrt(0.5)
        self.assertEqual(tuple(round(a, 9) for a in am.quaternion_to_euler_xyz([0, 0, 0, 1])), (0, 0, 0))
        self.assertEqual(tuple(round(a, 9) for a in am.quaternion_to_euler_xyz([s, 0, 0, s])), (90, 0, 0))
        for q in ([0, s, 0, s], [0, -s, 0, s], [0.5, 0.5, 0.5, 0.5], [0.5, -0.5, 0.5, 0.5]):
            self.assert_same_rotation(q)
        # Y at +-90 degrees after a turn about X: the turn must survive the lock.
        for y in (90.0, -90.0):
            for x in (30.0, -120.0):
                qx = [math.sin(math.radians(x) / 2), 0, 0, math.cos(math.radians(x) / 2)]
                qy = [0, math.sin(math.radians(y) / 2), 0, math.cos(math.radians(y) / 2)]
                # qy * qx: X first, then Y.
                q = [qy[3] * qx[0] + qy[0] * qx[3] + qy[1] * qx[2] - qy[2] * qx[1],
                     qy[3] * qx[1] - qy[0] * qx[2] + qy[1] * qx[3] + qy[2] * qx[0],
                     qy[3] * qx[2] + qy[0] * qx[1] - qy[1] * qx[0] + qy[2] * qx[3],
                     qy[3] * qx[3] - qy[0] * qx[0] - qy[1] * qx[1] - qy[2] * qx[2]]
                self.assert_same_rotation(q)
                self.assertAlmostEqual(am.quaternion_to_euler_xyz(q)[1], y, places=6)
        with self.assertRaises(am.AutorigError):
            am.quaternion_to_euler_xyz([0, 0, 0, 0])


def joint(id, parent, position=(0, 0, 0)):
    return {"id": id, "parent": parent, "position": list(position), "rotation": [0, 0, 0, 1]}


class JointPlan(unittest.TestCase):
    def test_parents_first_with_maya_names(self):
        joints = [joint("hand.L", "arm.L", (3, 0, 0)), joint("arm.L", "root", (1, 0, 0)),
                  joint("root", None), joint("tail", "root", (0, -1, 0))]
        plan = am.joint_plan(joints, ["hand_L", "arm_L", "root", "tail"])
        order = [p["id"] for p in plan]
        self.assertEqual(sorted(order), sorted(j["id"] for j in joints))
        for p in plan:
            if p["parent"] is not None:
                parent_at = [q["name"] for q in plan].index(p["parent"])
                self.assertLess(parent_at, order.index(p["id"]), p["id"])
        by_id = {p["id"]: p for p in plan}
        self.assertEqual(by_id["hand.L"]["name"], "hand_L")
        self.assertEqual(by_id["hand.L"]["parent"], "arm_L")
        self.assertIsNone(by_id["root"]["parent"])
        self.assertEqual(by_id["hand.L"]["position"], [3, 0, 0])
        self.assertEqual(by_id["tail"]["orient"], (0.0, 0.0, 0.0))

    def test_names_follow_the_files_order_like_the_xml_writer(self):
        # The names are given in the file's order ("a.b" first keeps "a_b", as maya_node_names
        # gives them), though "a_b" is placed first.
        plan = am.joint_plan([joint("a.b", "a_b"), joint("a_b", None)], ["a_b", "a_b_1"])
        self.assertEqual([(p["id"], p["name"]) for p in plan], [("a_b", "a_b_1"), ("a.b", "a_b")])

    def test_refuses_missing_parents_cycles_and_duplicates(self):
        for bad in ([joint("a", "nobody")], [joint("a", "b"), joint("b", "a")], [joint("a", None), joint("a", None)]):
            with self.assertRaises(am.AutorigError):
                am.joint_plan(bad, [j["id"] for j in bad])
        with self.assertRaises(am.AutorigError):
            am.joint_plan([joint("a", None)], ["a", "b"])  # a name per joint


class DenseWeights(unittest.TestCase):
    def test_vertex_major_in_the_influence_order_given(self):
        w = am.read_weights_json(WEIGHTS)
        values = am.dense_weights(w, ["b", "root_C", "a"])
        self.assertEqual(values, [0.0, 0.0, 1.0,
                                  1.0, 0.0, 0.0,
                                  0.75, 0.0, 0.25,
                                  1.0, 0.0, 0.0])

    def test_every_weighted_joint_must_be_an_influence(self):
        with self.assertRaises(am.AutorigError):
            am.dense_weights(am.read_weights_json(WEIGHTS), ["a", "root_C"])
        # A joint without weights may be missing.
        self.assertEqual(len(am.dense_weights(am.read_weights_json(WEIGHTS), ["a", "b"])), 8)

    def test_every_vertex_needs_a_weight(self):
        data = json.loads(json.dumps(WEIGHTS))
        data["joints"][2] = {"joint": "b", "index": 2, "vertices": [1, 2], "weights": [1.0, 0.75]}
        with self.assertRaises(am.AutorigError) as e:
            am.dense_weights(am.read_weights_json(data), ["root_C", "a", "b"])
        self.assertIn("first: 3", str(e.exception))


class FakeAutorig(object):
    """The part of the `autorig` module skin_with_module calls, recording rigid_skin's keywords and
    returning one vertex blended over two joints (a smooth result)."""

    class Error(Exception):
        pass

    def __init__(self):
        self.calls = []

    def load_rig(self, rig, guides):
        return ("rig", rig, guides)

    def rigid_skin(self, positions, faces, rig, **options):
        self.calls.append(options)
        weights = {"format": "autorig-weights", "version": 1, "vertex_count": 1, "joints": [
            {"joint": "a", "index": 0, "vertices": [0], "weights": [0.75]},
            {"joint": "b", "index": 1, "vertices": [0], "weights": [0.25]}]}
        skeleton = {"format": "autorig-skeleton", "joints": [
            {"id": "a", "parent": None, "position": [0, 0, 0]},
            {"id": "b", "parent": "a", "position": [0, 1, 0]}]}

        class Result(object):
            unmatched_overrides = []

            def weights(self):
                return weights

            def skeleton(self):
                return skeleton

            def report(self):
                return {"shells": [{"treatment": "smooth"}]}

            def summary(self):
                return "skinned\n"

        return Result()

    def maya_node_names(self, ids):
        return list(ids)


class ModeReachesAutorig(unittest.TestCase):
    MESH = ([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)], [3], [0, 1, 2])

    def test_the_module_gets_mode_auto_by_default(self):
        fake = FakeAutorig()
        am.skin_with_module(fake, *self.MESH, rig="r.json")
        am.skin_with_module(fake, *self.MESH, rig="r.json", mode="smooth")
        self.assertEqual([c["mode"] for c in fake.calls], ["auto", "smooth"])

    def test_the_module_paths_weights_keep_every_influence(self):
        weights, _, _, _, report = am.skin_with_module(FakeAutorig(), *self.MESH, rig="r.json",
                                                       mode="smooth")
        self.assertEqual(report["shells"][0]["treatment"], "smooth")
        self.assertEqual(am.dense_weights(weights, ["b", "a"]), [0.25, 0.75])

    def test_the_cli_gets_mode_auto_by_default(self):
        folder = support.fresh_dir(self)
        fake = os.path.join(folder, "autorig")
        record = os.path.join(folder, "args.txt")
        with open(fake, "w") as f:  # records its arguments, then fails as autorig does
            f.write("#!/bin/sh\nprintf '%%s\\n' \"$@\" >> '%s'\necho 'autorig: error: fake' >&2\nexit 2\n"
                    % record)
        os.chmod(fake, 0o755)
        for mode in (None, "rigid", "smooth"):
            options = {} if mode is None else {"mode": mode}
            with self.assertRaises(am.AutorigError) as caught:
                am.skin_with_cli(*self.MESH, rig="r.json", autorig_cli=fake,
                                 work_dir=os.path.join(folder, "work"), **options)
            self.assertEqual(str(caught.exception), "fake")
        with open(record) as f:
            args = f.read().splitlines()
        modes = [args[i + 1] for i, a in enumerate(args) if a == "--mode"]
        self.assertEqual(modes, ["auto", "rigid", "smooth"])
        self.assertEqual(args[0], "rig")


if __name__ == "__main__":
    unittest.main()
