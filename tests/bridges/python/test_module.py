"""The Python module's own behaviour: rigs (template, skeleton file and dict, joints from Python),
meshes from lists, n-gons and numpy buffers in the caller's vertex order, shells, every strategy,
overrides (file and dict), the modes (rigid, smooth, auto: which shells are blended, with the CLI's
weights and report), and errors as autorig.Error with the CLI's text."""

import array
import glob
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import textwrap
import unittest

import numpy

import autorig
import support


def assert_close(case, a, b, where="", tolerance=1e-7):
    """Equal JSON-like values, numbers within `tolerance`."""
    if isinstance(a, float) or isinstance(b, float):
        case.assertAlmostEqual(a, b, delta=tolerance, msg=where)
    elif isinstance(a, dict):
        case.assertIsInstance(b, dict, where)
        case.assertEqual(list(a), list(b), where)
        for k in a:
            assert_close(case, a[k], b[k], where + "/" + k, tolerance)
    elif isinstance(a, list):
        case.assertIsInstance(b, list, where)
        case.assertEqual(len(a), len(b), where)
        for i, (x, y) in enumerate(zip(a, b)):
            assert_close(case, x, y, f"{where}/{i}", tolerance)
    else:
        case.assertEqual(a, b, where)


def biped():
    return autorig.load_rig(os.path.join(support.CONFIGS, "biped.json"),
                            os.path.join(support.CONFIGS, "biped.guides.json"))


def brachur():
    return autorig.load_rig(support.BRACHUR, support.BRACHUR_GUIDES)


def box(center, size, first=0):
    """A closed box as 8 positions and 6 quads (n-gons), vertex numbers from `first`."""
    cx, cy, cz = center
    sx, sy, sz = size
    positions = [[cx + sx * (i & 1 and 1 or -1) / 2, cy + sy * (i & 2 and 1 or -1) / 2,
                  cz + sz * (i & 4 and 1 or -1) / 2] for i in range(8)]
    quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    return positions, [[first + i for i in q] for q in quads]


def boxes_along(rig, joints):
    """One small box at the middle of each named joint's bone (joint -> next joint), so each box
    belongs to that joint."""
    skeleton = rig.skeleton()
    by_id = {j["id"]: j for j in skeleton["joints"]}
    positions, faces = [], []
    for name in joints:
        j = by_id[name]
        a, b = j["position"], by_id[j["next"]]["position"]
        mid = [(x + y) / 2 for x, y in zip(a, b)]
        p, f = box(mid, (1.0, 1.0, 1.0), len(positions))
        positions += p
        faces += f
    return positions, faces


class TestRigs(unittest.TestCase):
    def test_template_and_skeleton_file(self):
        rig = brachur()
        self.assertEqual(rig.name, "brachur")
        self.assertGreater(len(rig), 100)
        skeleton = rig.skeleton()
        self.assertEqual(skeleton["format"], "autorig-skeleton")
        self.assertEqual([j["id"] for j in skeleton["joints"]], rig.joint_names)
        # The controls come with it (docs/templates.md, "Controls"): a leg's IK reaches its ankle.
        controls = {c["name"]: c for c in skeleton["controls"]}
        ik = controls["leg_L_ik_ctrl"]["constraints"][0]
        self.assertEqual((ik["kind"], ik["tip"], ik["pole"]), ("ik", "leg_L_ankle", "leg_L_pole_ctrl"))
        # The skeleton file the CLI builds is the same document, and loads back to the same rig.
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "s.json")
            run = support.run_cli("build", support.BRACHUR, "--guides", support.BRACHUR_GUIDES, "-o", path)
            self.assertEqual(run.returncode, 0, run.stderr)
            self.assertEqual(support.load_json(path), skeleton)
            with open(path) as f:
                self.assertEqual(f.read(), rig.skeleton_text())
            # Read back: the same rig, to the file's 9 decimals.
            assert_close(self, autorig.load_rig(path).skeleton(), skeleton)
        assert_close(self, autorig.rig_from_skeleton(skeleton).skeleton(), skeleton)

    def test_chain_end_markers(self):
        """A template's chain end markers are leaves a module made (the fingers' and toes' ends),
        the same when the skeleton is read back; a rig from bare joints has none."""
        rig = brachur()
        markers = rig.chain_end_markers
        skeleton = rig.skeleton()
        parents = {j["parent"] for j in skeleton["joints"]}
        modules = {j["id"]: j["module"] for j in skeleton["joints"]}
        self.assertGreater(len(markers), 4)
        for m in markers:
            self.assertNotIn(m, parents, m)
            self.assertTrue(modules[m], m)
        self.assertEqual(autorig.rig_from_skeleton(skeleton).chain_end_markers, markers)
        joints = autorig.rig_from_joints(["root", "tip"], [None, 0], [[0, 0, 0], [0, 1, 0]])
        self.assertEqual(joints.chain_end_markers, [])

    def test_joints_from_python_match_an_imported_skeleton(self):
        models = support.shared_models(".glb")
        if not models:
            self.skipTest("no shared models")
        gltf = autorig.read_skinned_gltf(models[0])
        s = gltf.rig.skeleton()
        names = [j["id"] for j in s["joints"]]
        parents = [j["parent"] for j in s["joints"]]  # names or None
        positions = numpy.array([j["position"] for j in s["joints"]])
        orientations = [j["orientation"] for j in s["joints"]]
        rig = autorig.rig_from_joints(names, parents, positions, orientations, name=s["name"])
        # The same skeleton (chains from the hierarchy, as the glTF reader makes them); the
        # orientations went through the file's 9 decimals, so numbers agree to 1e-7.
        assert_close(self, rig.skeleton(), s)

    def test_joints_out_of_order_are_put_parents_first(self):
        names = ["hand", "root", "arm", "tip"]
        parents = [2, None, "root", 0]
        positions = [[3, 0, 0], [0, 0, 0], [1, 0, 0], [4, 0, 0]]
        rig = autorig.rig_from_joints(names, parents, positions)
        self.assertEqual(rig.joint_names, ["root", "arm", "hand", "tip"])
        self.assertEqual(rig.parents, [-1, 0, 1, 2])
        numpy.testing.assert_array_equal(rig.positions, [[0, 0, 0], [1, 0, 0], [3, 0, 0], [4, 0, 0]])
        chains = rig.skeleton()["chains"]
        self.assertEqual([c["joints"] for c in chains], [["root", "arm", "hand", "tip"]])

    def test_joint_errors(self):
        cases = [
            (dict(names=["a", "b"], parents=[None, "c"], positions=[[0, 0, 0]] * 2),
             "<joints>: at parents[1]: unknown parent joint 'c'"),
            (dict(names=["a", "b"], parents=[1, 0], positions=[[0, 0, 0]] * 2),
             "<joints>: at parents: the parents form a cycle: a -> b -> a"),
            (dict(names=["a", "a"], parents=[None, 0], positions=[[0, 0, 0]] * 2),
             "<joints>: at joint 1 ('a'): duplicate joint ID 'a'"),
            (dict(names=["a"], parents=[None], positions=[[0, math.nan, 0]]),
             "<joints>: at joint 0 ('a'): the position is not finite (NaN or infinity)"),
            (dict(names=["a", "b"], parents=[None, 0], positions=[[0, 0, 0]]),
             "<joints>: at positions: expected one position per joint (2), got 1"),
            (dict(names=["a", "b"], parents=[None, 5], positions=[[0, 0, 0]] * 2),
             "<joints>: at parents[1]: parent index 5 is out of range (there are 2 joints)"),
            (dict(names=[], parents=[], positions=[]), "<joints>: at names: a rig needs at least one joint"),
        ]
        for kwargs, message in cases:
            with self.subTest(message=message):
                with self.assertRaises(autorig.Error) as caught:
                    autorig.rig_from_joints(**kwargs)
                self.assertEqual(str(caught.exception), message)


class TestMeshes(unittest.TestCase):
    def test_caller_order_ngons_and_buffers(self):
        rig = brachur()
        joints = ["arm_L_1", "arm_R_1", "spine_C_2", "tail_C_3", "neck_C_1"]
        joints = [j for j in joints if j in rig.joint_names] or rig.joint_names[1:6]
        positions, faces = boxes_along(rig, joints)
        # A vertex no face uses: still weighted (to the joint nearest to it).
        positions.append([0.0, 0.0, 0.0])
        base = autorig.rigid_skin(positions, faces, rig)
        self.assertEqual(base.vertex_count, len(positions))
        self.assertEqual(len(base.shells), len(joints))
        joint_of = base.vertex_joints
        self.assertEqual(joint_of.shape, (len(positions),))
        self.assertTrue((joint_of >= 0).all())
        self.assertEqual(base.shells.shell_of[-1], -1)
        for b in range(len(joints)):
            self.assertEqual(len(set(joint_of[8 * b:8 * b + 8])), 1, "a box is one shell on one joint")

        # The same mesh as numpy arrays of several types, a flat list, array.array, quads as (m, 4).
        variants = {
            "float32": (numpy.array(positions, dtype=numpy.float32), faces, None),
            "float64 flat": (numpy.array(positions, dtype=numpy.float64).ravel(), faces, None),
            "quads array": (positions, numpy.array(faces, dtype=numpy.uint32), None),
            "flat faces": (positions, numpy.array(faces, dtype=numpy.int64).ravel(), [4] * len(faces)),
            "array.array": (array.array("d", [c for p in positions for c in p]),
                            array.array("i", [i for f in faces for i in f]), array.array("i", [4] * len(faces))),
            "non-contiguous": (numpy.array([[c for p in positions for c in (p[0], 9, p[1], 9, p[2])]]
                                           , dtype=numpy.float64).reshape(-1, 5)[:, ::2], faces, None),
            "tuples": (tuple(tuple(p) for p in positions), tuple(tuple(f) for f in faces), None),
        }
        for name, (p, f, sizes) in variants.items():
            with self.subTest(variant=name):
                r = autorig.rigid_skin(p, f, rig, face_sizes=sizes)
                numpy.testing.assert_array_equal(r.vertex_joints, joint_of)
                self.assertEqual(r.weights(), base.weights())

        # Triangles instead of quads (fan split): the same shells, the same joints.
        tris = [[q[0], q[i], q[i + 1]] for q in faces for i in (1, 2)]
        numpy.testing.assert_array_equal(autorig.rigid_skin(positions, tris, rig).vertex_joints, joint_of)

        # Mixed sizes (3-, 4- and 5-gons) come back as given.
        mixed = [list(q) for q in faces]
        mixed[0] = [faces[0][0], faces[0][1], faces[0][2]]
        mixed.append([faces[0][0], faces[0][2], faces[0][3], faces[1][0], faces[1][1]])  # a pentagon
        mesh = autorig.Mesh(positions, mixed)
        self.assertEqual(mesh.faces, mixed)
        self.assertEqual(list(mesh.face_sizes), [len(f) for f in mixed])

        # The caller's vertex order is kept: shuffle the vertices, and the weights follow them.
        order = list(range(len(positions)))
        random.Random(4).shuffle(order)
        new_index = {old: new for new, old in enumerate(order)}
        shuffled = [positions[old] for old in order]
        shuffled_faces = [[new_index[i] for i in f] for f in faces]
        r = autorig.rigid_skin(shuffled, shuffled_faces, rig)
        for new, old in enumerate(order):
            self.assertEqual(r.vertex_joints[new], joint_of[old])
        numpy.testing.assert_array_equal(autorig.Mesh(shuffled, shuffled_faces).positions,
                                         numpy.array(shuffled, dtype=numpy.float32))

    def test_read_mesh_keeps_the_file(self):
        mesh = autorig.read_mesh(support.PIECES_OBJ)
        positions, faces, objects = support.read_obj(support.PIECES_OBJ)
        self.assertEqual(mesh.vertex_count, 16)
        self.assertEqual(mesh.faces, faces)
        numpy.testing.assert_array_equal(mesh.positions, numpy.array(positions, dtype=numpy.float32))
        self.assertEqual(list(mesh.objects), objects)

    def test_a_mesh_in_other_units_or_axes_is_refused_with_the_keyword_that_fits(self):
        rig = brachur()
        positions, faces = boxes_along(rig, ["spine_C_1", "leg_L_knee", "arm_L_elbow"])
        # The same boxes in metres (Brachur is in centimetres), then in metres and Z-up.
        metres = [[x / 100 for x in p] for p in positions]
        z_up = [[x, -z, y] for x, y, z in metres]
        with self.assertRaises(autorig.Error) as caught:
            autorig.rigid_skin(metres, faces, rig, name="Cube")
        self.assertIn("times smaller than its rig", str(caught.exception))
        self.assertIn("Give mesh_scale=100 to scale it into the rig's units, or mesh_scale=1",
                      str(caught.exception))
        self.assertEqual(caught.exception.file, "Cube")
        with self.assertRaises(autorig.Error) as caught:
            autorig.rigid_skin(z_up, faces, rig, name="Cube", mesh_scale=100)
        self.assertIn("the mesh lies along other axes than its rig", str(caught.exception))
        self.assertIn('Give mesh_up="z" to turn it, or mesh_up="y"', str(caught.exception))
        as_cm = autorig.rigid_skin(positions, faces, rig)
        for mesh, keywords in ((metres, {"mesh_scale": 100}),
                               (z_up, {"mesh_scale": 100, "mesh_up": "z"})):
            result = autorig.rigid_skin(mesh, faces, rig, **keywords)
            # The same weights, and the skeleton in the mesh's space, where the boxes are.
            self.assertEqual(list(result.vertex_joints), list(as_cm.vertex_joints))
            knee = next(j for j in result.skeleton()["joints"] if j["id"] == "leg_L_knee")
            rig_knee = next(j for j in rig.skeleton()["joints"] if j["id"] == "leg_L_knee")
            expected = [x / 100 for x in rig_knee["position"]]
            if "mesh_up" in keywords:
                expected = [expected[0], -expected[2], expected[1]]
            assert_close(self, knee["position"], expected, "knee", 1e-6)
        for keywords, pointer in (({"mesh_scale": 0}, "mesh_scale"), ({"mesh_scale": math.nan}, "mesh_scale"),
                                  ({"mesh_up": "w"}, "mesh_up")):
            with self.assertRaises(autorig.Error) as caught:
                autorig.rigid_skin(positions, faces, rig, **keywords)
            self.assertEqual(caught.exception.pointer, pointer, str(caught.exception))

    def test_mesh_errors(self):
        square = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
        cases = [
            ((square, [[0, 1, 2], [0, 2, 9]]),
             "<mesh>: at face 1: vertex index 9 is out of range (the mesh has 4 vertices)"),
            ((square, [[0, 1]]), "<mesh>: at face 0: a face needs at least 3 vertices"),
            ((square, [[0, -1, 2]]), "<mesh>: at face 0[1]: expected a whole number >= 0, got -1"),
            ((square, [[0, 1.5, 2]]), "<mesh>: at face 0[1]: expected a whole number, got float"),
            ((square[:3] + [[0, math.inf, 0]], [[0, 1, 2]]),
             "<mesh>: at vertex 3: the position is not finite (NaN or infinity)"),
            ((square, []), "<mesh>: the mesh has no faces"),
            (([[0, 0], [1, 0], [1, 1]], [[0, 1, 2]]), "<mesh>: at positions[0]: expected 3 numbers, got 2"),
            ((numpy.zeros((4, 2)), [[0, 1, 2]]),
             "<mesh>: at positions: expected an array of shape (n, 3) or a flat array of n*3 numbers, got shape (4, 2)"),
            ((square, numpy.array([0.0, 1.0, 2.0])),
             "<mesh>: at faces: expected whole numbers (an integer array), got format 'd'"),
            ((square, [0, 1, 2, 3]),
             "<mesh>: at faces: a flat list of indices without face_sizes is read as triangles, but its length 4 is not a multiple of 3"),
            ((square, "0 1 2"), "<mesh>: at faces: expected a sequence of faces (each a sequence of vertex indices) or an integer array, got str"),
            (([], [[0, 1, 2]]), "<mesh>: at positions: the mesh has no vertices"),
        ]
        rig = biped()
        for args, message in cases:
            with self.subTest(message=message):
                with self.assertRaises(autorig.Error) as caught:
                    autorig.rigid_skin(*args, rig)
                self.assertEqual(str(caught.exception), message)
                self.assertIsInstance(caught.exception, Exception)
        # A DCC names its mesh: messages (and the report) use that name as they use a file's path.
        with self.assertRaises(autorig.Error) as caught:
            autorig.rigid_skin(square, [[0, 1, 2], [0, 2, 9]], rig, name="Cube.001")
        self.assertEqual(str(caught.exception),
                         "Cube.001: at face 1: vertex index 9 is out of range (the mesh has 4 vertices)")
        self.assertEqual((caught.exception.file, caught.exception.pointer), ("Cube.001", "face 1"))
        # A unit square is 178 times smaller than Brachur: mesh_scale=1 skins it as it is.
        self.assertEqual(autorig.rigid_skin(square, [[0, 1, 2, 3]], rig, name="Cube.001",
                                            mesh_scale=1).report()["mesh"], "Cube.001")
        with self.assertRaises(autorig.Error) as caught:
            autorig.Mesh(square, [0, 1, 2, 3], face_sizes=[3, 2])
        self.assertEqual(str(caught.exception),
                         "<mesh>: at face_sizes: the face sizes add up to 5 indices, but 4 were given")


class TestMayaNamesAndSummary(unittest.TestCase):
    def test_maya_node_names_are_the_deformer_weights_writers(self):
        # The same cases as tests/skinning/test_maya_weights.cpp; bytes of UTF-8, as in C++.
        self.assertEqual(autorig.maya_node_names(["arm.L", "arm_L", "2nd joint", "arm-L", "ok_C_1"]),
                         ["arm_L", "arm_L_1", "_2nd_joint", "arm_L_2", "ok_C_1"])
        self.assertEqual(autorig.maya_node_names(["épaule"]), ["__paule"])
        # In the order given: the first keeps the plain name.
        self.assertEqual(autorig.maya_node_names(["a.b", "a_b"]), ["a_b", "a_b_1"])

    def test_summary_names_the_mesh_and_counts(self):
        # Its every line against the CLI's is tests/bridges/maya's test_module; here the first.
        rig = biped()
        r = autorig.rigid_skin(autorig.read_mesh(support.PIECES_OBJ), rig)
        self.assertTrue(r.summary().startswith(
            "skinned %s: 16 vertices, %d shells, %d joints (%s), strategy %s\n"
            % (support.PIECES_OBJ, len(r.shells), len(rig), rig.name, r.strategy)), r.summary())


class TestStrategiesAndOverrides(unittest.TestCase):
    def test_every_strategy(self):
        names = [s["name"] for s in autorig.strategies()]
        self.assertEqual(names[0], autorig.default_strategy())
        self.assertEqual(set(names), {"auto", "bone_rank", "bone_fit", "u_direction", "nearest_center"})
        obj = support.example_obj() or support.PIECES_OBJ
        mesh = autorig.read_mesh(obj)
        rig = brachur()
        shells = autorig.find_shells(mesh)
        for name in names:
            with self.subTest(strategy=name):
                r = autorig.rigid_skin(mesh, rig, strategy=name)
                self.assertEqual(r.strategy, name)
                self.assertEqual(r.report()["strategy"], name)
                joints = r.vertex_joints
                self.assertEqual(len(joints), mesh.vertex_count)
                self.assertTrue((joints >= 0).all(), "every vertex has a joint")
                for s in range(len(shells)):
                    self.assertEqual(len(set(joints[shells.members(s)])), 1, f"shell {s} is on one joint")
                self.assertEqual(list(r.shell_joints),
                                 [rig.joint_index(e["joint"]) for e in r.report()["shells"]])
        self.assertEqual(autorig.rigid_skin(mesh, rig).strategy, autorig.default_strategy())

    def test_overrides_dict_and_file(self):
        obj = support.example_obj() or support.PIECES_OBJ
        mesh = autorig.read_mesh(obj)
        rig = brachur()
        base = autorig.rigid_skin(mesh, rig)
        shells = base.shells
        target_shell = 0
        old_joint = base.shell_joints[target_shell]
        new_joint = next(j for j in rig.joint_names if rig.joint_index(j) != old_joint)
        key = shells.key(target_shell)
        overrides = {"overrides": [
            {"shell": {"center": list(key["center"]), "vertices": key["vertices"]}, "joint": new_joint,
             "note": "moved by the test"},
            {"shell": {"center": [1e6, 1e6, 1e6], "vertices": 3}, "joint": new_joint},
        ]}
        fixed = autorig.rigid_skin(mesh, rig, overrides=overrides)
        members = shells.members(target_shell)
        self.assertTrue((fixed.vertex_joints[members] == rig.joint_index(new_joint)).all())
        others = numpy.setdiff1d(numpy.arange(mesh.vertex_count), members)
        numpy.testing.assert_array_equal(fixed.vertex_joints[others], base.vertex_joints[others])
        self.assertTrue(fixed.report()["shells"][target_shell]["overridden"])
        self.assertEqual(len(fixed.unmatched_overrides), 1)
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "overrides.json")
            support.write_json(path, overrides)
            from_file = autorig.rigid_skin(mesh, rig, overrides=path)
            self.assertEqual(from_file.weights(), fixed.weights())
            # The CLI with the same file: the same weights, report and warning.
            w, r, _, stderr = support.cli_skin(["--rig", support.BRACHUR, "--guides", support.BRACHUR_GUIDES],
                                               mesh=obj, overrides=path)
            self.assertEqual(fixed.weights(), w)
            self.assertEqual(from_file.report(), r)
            self.assertEqual(from_file.unmatched_overrides, support.cli_warnings(stderr))
            # From the dict, the report and warnings name "<overrides>" where the file's name was.
            self.assertEqual(json.dumps(fixed.report()), json.dumps(r).replace(path, "<overrides>"))
            self.assertEqual(fixed.unmatched_overrides,
                             [m.replace(path, "<overrides>") for m in support.cli_warnings(stderr)])

    def test_a_ball_on_a_joint_goes_to_the_side_ball_joints_names(self):
        # A sphere centred on the knee of an imported chain: hip and knee move it the same.
        import math
        rig = autorig.rig_from_joints(["hip", "knee", "foot"], [-1, 0, 1],
                                      [[0, 20, 0], [0, 10, 0], [0, 0, 0]])
        positions, faces = [[0, 11.5, 0], [0, 8.5, 0]], []
        rings, segments = 16, 24
        for r in range(1, rings):
            for k in range(segments):
                th, ph = math.pi * r / rings, 2 * math.pi * k / segments
                positions.append([1.5 * math.sin(th) * math.cos(ph), 10 + 1.5 * math.cos(th),
                                  1.5 * math.sin(th) * math.sin(ph)])
        at = lambda r, k: 2 + (r - 1) * segments + k % segments
        for k in range(segments):
            faces.append([0, at(1, k + 1), at(1, k)])
            faces.append([1, at(rings - 1, k), at(rings - 1, k + 1)])
        for r in range(1, rings - 1):
            for k in range(segments):
                faces.append([at(r, k), at(r, k + 1), at(r + 1, k + 1), at(r + 1, k)])
        # The thigh and the shin, so that both joints lie in the mesh.
        p1, f1 = box((0, 15, 3), (2, 8, 2), len(positions))
        p2, f2 = box((0, 5, 3), (2, 8, 2), len(positions) + len(p1))
        positions, faces = positions + p1 + p2, faces + f1 + f2
        parent = autorig.rigid_skin(positions, faces, rig, ball_joints="parent")
        child = autorig.rigid_skin(positions, faces, rig)
        self.assertEqual(parent.shell_joints[0], rig.joint_index("hip"))
        self.assertEqual(child.shell_joints[0], rig.joint_index("knee"))
        self.assertTrue(parent.report()["shells"][0]["equivalent"])
        with self.assertRaises(autorig.Error) as caught:
            autorig.rigid_skin(positions, faces, rig, ball_joints="middle")
        self.assertIn("ball_joints", str(caught.exception))

    def test_joints_that_do_not_deform(self):
        # An imported leg with an IK target: the name rule leaves it out, the keywords add to it.
        names = ["root", "hip", "knee", "foot", "IK_Foot_L"]
        parents = [-1, 0, 1, 2, 0]
        positions = [[0, 0, 0], [0, 20, 0], [0, 10, 1], [0, 1, 0], [0, 1, 0]]
        rig = autorig.rig_from_joints(names, parents, positions)
        p1, f1 = box((0, 15, 0), (2, 8, 2))
        p2, f2 = box((0, 5, 0.5), (2, 8, 2), len(p1))
        r = autorig.rigid_skin(p1 + p2, f1 + f2, rig)
        self.assertEqual(r.left_out_joints,
                         [{"joint": "IK_Foot_L", "index": 4, "rule": "name", "why": "name: IK"}])
        self.assertEqual(r.report()["left_out_joints"], r.left_out_joints)
        self.assertIn("left out 1 joint that does not deform: IK_Foot_L (name: IK)", r.summary())
        more = autorig.rigid_skin(p1 + p2, f1 + f2, rig, no_deform=["knee"])
        self.assertEqual([j["joint"] for j in more.left_out_joints], ["knee", "IK_Foot_L"])
        self.assertNotIn(rig.joint_index("knee"), list(more.shell_joints))
        only = autorig.rigid_skin(p1 + p2, f1 + f2, rig, deform_joints=["hip", "knee"])
        self.assertEqual([j["why"] for j in only.left_out_joints], ["not in deform_joints"] * 3)
        with self.assertRaises(autorig.Error) as caught:
            autorig.rigid_skin(p1 + p2, f1 + f2, rig, no_deform=["kne"])
        self.assertEqual(str(caught.exception),
                         "<options>: at no_deform: the rig has no joint named 'kne' (did you mean 'knee'?)")

    def test_override_errors(self):
        mesh = autorig.read_mesh(support.PIECES_OBJ)
        rig = brachur()
        bad = {"overrides": [{"shell": {"center": [0, 0, 0], "vertices": 4}, "joint": "arm_L_9999"}]}
        with self.assertRaises(autorig.Error) as caught:
            autorig.rigid_skin(mesh, rig, overrides=bad)
        self.assertTrue(str(caught.exception).startswith("<overrides>: at /overrides/0/joint: the skeleton has no joint 'arm_L_9999'"),
                        str(caught.exception))
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "bad.json")
            support.write_json(path, bad)
            with self.assertRaises(autorig.Error) as from_file:
                autorig.rigid_skin(mesh, rig, overrides=path)
            self.assertEqual(str(from_file.exception),
                             support.cli_error("skin", "--rig", support.BRACHUR, "--guides", support.BRACHUR_GUIDES,
                                               "--mesh", support.PIECES_OBJ, "-o", os.path.join(tmp, "w.json"),
                                               "--overrides", path))
            self.assertEqual(str(caught.exception), str(from_file.exception).replace(path, "<overrides>"))
        with self.assertRaises(autorig.Error) as caught:
            autorig.rigid_skin(mesh, rig, overrides={"overrides": [{"shell": {"center": [0, 0], "vertices": 4},
                                                                    "joint": "x"}]})
        self.assertEqual(str(caught.exception), "<overrides>: at /overrides/0/shell/center: expected three numbers [x, y, z]")
        with self.assertRaises(autorig.Error) as caught:
            autorig.rigid_skin(mesh, rig, overrides=[1, 2])
        self.assertIn("expected the path of an overrides file or a dict", str(caught.exception))


def tube(radius=0.2, rings=20, segments=12, step=0.1):
    """An open tube up the y axis from y = 0, `rings` rings of `segments` vertices, quads between
    them: (positions, faces)."""
    positions = [[radius * math.cos(2 * math.pi * s / segments), step * r,
                  radius * math.sin(2 * math.pi * s / segments)]
                 for r in range(rings) for s in range(segments)]
    at = lambda r, s: r * segments + s % segments
    faces = [[at(r, s), at(r, s + 1), at(r + 1, s + 1), at(r + 1, s)]
             for r in range(rings - 1) for s in range(segments)]
    return positions, faces


def leg():
    """An imported chain up the y axis: hip (origin), knee (y = 1), foot (y = 2)."""
    return autorig.rig_from_joints(["hip", "knee", "foot"], [None, 0, 1], [[0, 0, 0], [0, 1, 0], [0, 2, 0]])


class TestModes(unittest.TestCase):
    """mode="auto"|"rigid"|"smooth": which shells are blended, and the weights that says."""

    def setUp(self):
        # The tube round the hip and knee bones (it bends at the knee), and a small plate beside
        # the hip's bone that holds no joint.
        positions, faces = tube()
        plate, plate_faces = box((0.5, 0.5, 0), (0.1, 0.3, 0.3), len(positions))
        self.positions, self.faces = positions + plate, faces + plate_faces
        self.tube_vertices = len(positions)
        self.rig = leg()

    def skin(self, **options):
        return autorig.rigid_skin(self.positions, self.faces, self.rig, **options)

    def assert_weights_sum_to_one(self, result):
        for v, influences in enumerate(result.vertex_weights()):
            self.assertGreaterEqual(len(influences), 1, f"vertex {v}")
            self.assertLessEqual(len(influences), 4, f"vertex {v}")
            self.assertAlmostEqual(sum(w for _, w in influences), 1.0, places=5, msg=f"vertex {v}")
            for joint, w in influences:
                self.assertTrue(0 < w <= 1, f"vertex {v}: {w}")
                self.assertIn(joint, range(len(self.rig)))

    def test_smooth_blends_every_shell(self):
        r = self.skin(mode="smooth")
        self.assertEqual(r.smooth_shells, [0, 1])
        report = r.report()
        self.assertEqual([s["treatment"] for s in report["shells"]], ["smooth", "smooth"])
        self.assertTrue(report["shells"][0]["treatment_reason"].startswith("smooth (--mode smooth)"),
                        report["shells"][0]["treatment_reason"])
        self.assertEqual(report["summary"]["smooth_shells"], 2)
        self.assert_weights_sum_to_one(r)
        weights = r.vertex_weights()
        blended = [v for v in range(self.tube_vertices) if len(weights[v]) > 1]
        self.assertGreater(len(blended), self.tube_vertices // 4)
        # Both joints of the blend, and vertex_joints names the heavier.
        hip, knee = self.rig.joint_index("hip"), self.rig.joint_index("knee")
        for v in blended:
            self.assertEqual({j for j, _ in weights[v]} & {hip, knee}, {hip, knee}, f"vertex {v}")
            self.assertEqual(r.vertex_joints[v], max(weights[v], key=lambda x: x[1])[0])
        self.assertIn("2 shells smooth (blended over the joints where their skin bends), 0 rigid\n",
                      r.summary())

    def test_rigid_puts_every_vertex_on_one_joint(self):
        r = self.skin(mode="rigid")
        self.assertEqual(r.smooth_shells, [])
        self.assertEqual([s["treatment"] for s in r.report()["shells"]], ["rigid", "rigid"])
        self.assertEqual(r.report()["summary"]["smooth_shells"], 0)
        weights = r.vertex_weights()
        self.assertEqual([len(w) for w in weights], [1] * len(self.positions))
        self.assertEqual([w[0][1] for w in weights], [1.0] * len(self.positions))
        self.assertNotIn("smooth (", r.summary())

    def test_auto_blends_the_bend_and_keeps_the_plate_rigid(self):
        r = self.skin()
        self.assertEqual(r.weights(), self.skin(mode="auto").weights(), "auto is the default")
        self.assertEqual(r.smooth_shells, [0])
        shells = r.report()["shells"]
        self.assertEqual(shells[0]["treatment"], "smooth")
        self.assertEqual(shells[1]["treatment"], "rigid")
        self.assertEqual(shells[1]["treatment_reason"], "rigid: no joint lies inside it, so none bends it")
        self.assert_weights_sum_to_one(r)
        weights = r.vertex_weights()
        self.assertTrue(any(len(weights[v]) > 1 for v in range(self.tube_vertices)))
        self.assertEqual({len(weights[v]) for v in range(self.tube_vertices, len(self.positions))}, {1})

    def test_an_unknown_mode_is_an_error_naming_mode(self):
        for bad in ("soft", "", "Smooth "):
            with self.subTest(mode=bad):
                with self.assertRaises(autorig.Error) as caught:
                    self.skin(mode=bad)
                self.assertEqual(caught.exception.pointer, "mode")
                self.assertEqual(str(caught.exception),
                                 '<options>: at mode: expected "auto", "rigid" or "smooth", not "%s"' % bad)

    def test_the_same_weights_and_report_as_the_cli(self):
        with tempfile.TemporaryDirectory() as tmp:
            obj, skeleton = os.path.join(tmp, "tube.obj"), os.path.join(tmp, "leg.json")
            support.write_text(obj, "".join("v %r %r %r\n" % tuple(p) for p in self.positions) +
                               "".join("f %s\n" % " ".join(str(i + 1) for i in f) for f in self.faces))
            support.write_text(skeleton, self.rig.skeleton_text())
            mesh, rig = autorig.read_mesh(obj), autorig.load_rig(skeleton)
            for mode in ("auto", "rigid", "smooth"):
                with self.subTest(mode=mode):
                    w, r = os.path.join(tmp, "w.json"), os.path.join(tmp, "r.json")
                    run = support.run_cli("skin", "--rig", skeleton, "--mesh", obj, "-o", w, "--report", r,
                                          "--mode", mode)
                    self.assertEqual(run.returncode, 0, run.stderr)
                    result = autorig.rigid_skin(mesh, rig, mode=mode)
                    self.assertEqual(result.weights(), support.load_json(w))
                    self.assertEqual(result.report(), support.load_json(r))

    def test_the_deer_is_smooth(self):
        deer = os.path.join(support.SHARED_DIR, "models", "corpus", "organic", "q_deer.glb")
        if not os.path.isfile(deer):
            self.skipTest(deer + " is absent")
        gltf = autorig.read_skinned_gltf(deer)
        r = autorig.rigid_skin(gltf.mesh, gltf.rig)
        self.assertEqual(r.smooth_shells, [0])
        self.assertEqual(r.report()["shells"][0]["treatment"], "smooth")
        counts = [len(w) for w in r.vertex_weights()]
        self.assertGreater(sum(c > 1 for c in counts), len(counts) // 4)
        self.assertLessEqual(max(counts), 4)
        rigid = autorig.rigid_skin(gltf.mesh, gltf.rig, mode="rigid")
        self.assertEqual({len(w) for w in rigid.vertex_weights()}, {1})


class TestErrorsAsTheCli(unittest.TestCase):
    def test_bad_templates(self):
        folder = os.path.join(support.TEST_DATA, "bad")
        cases = sorted(p for p in glob.glob(os.path.join(folder, "*.json")) if not p.endswith(".guides.json"))
        self.assertGreater(len(cases), 20)
        with tempfile.TemporaryDirectory() as tmp:
            for template in cases:
                guides = ""
                expect = template[:-5] + ".expect"
                if os.path.exists(expect):
                    with open(expect) as f:
                        for line in f:
                            if line.startswith("guides:"):
                                guides = os.path.join(folder, line.split(":", 1)[1].strip())
                with self.subTest(template=os.path.basename(template)):
                    args = ["skin", "--rig", template, "--mesh", support.PIECES_OBJ, "-o", os.path.join(tmp, "w.json")]
                    if guides:
                        args += ["--guides", guides]
                    message = support.cli_error(*args)
                    with self.assertRaises(autorig.Error) as caught:
                        autorig.load_rig(template, guides)
                    self.assertEqual(str(caught.exception), message)
                    e = caught.exception
                    self.assertTrue(e.file.startswith(folder), e.file)  # the case, its guides, or what it extends
                    self.assertIn(e.message, message)

    def test_bad_meshes(self):
        folder = os.path.join(support.TEST_DATA, "meshes", "bad")
        cases = sorted(glob.glob(os.path.join(folder, "*.*")))
        cases = [c for c in cases if not c.endswith(".md")]
        self.assertGreater(len(cases), 10)
        with tempfile.TemporaryDirectory() as tmp:
            for mesh in cases + [os.path.join(tmp, "missing.obj"), os.path.join(tmp, "mesh.xyz")]:
                with self.subTest(mesh=os.path.basename(mesh)):
                    if mesh.endswith(".xyz"):
                        support.write_text(mesh, "x")
                    message = support.cli_error("skin", "--rig", support.BRACHUR, "--guides", support.BRACHUR_GUIDES,
                                                "--mesh", mesh, "-o", os.path.join(tmp, "w.json"))
                    with self.assertRaises(autorig.Error) as caught:
                        autorig.read_mesh(mesh)
                    self.assertEqual(str(caught.exception), message)

    def test_unknown_strategy_and_output(self):
        mesh = autorig.read_mesh(support.PIECES_OBJ)
        rig = biped()
        with self.assertRaises(autorig.Error) as caught:
            autorig.rigid_skin(mesh, rig, strategy="bone_fits")
        run = support.run_cli("skin", "--rig", os.path.join(support.CONFIGS, "biped.json"), "--mesh",
                              support.PIECES_OBJ, "-o", "/tmp/never.json", "--strategy", "bone_fits")
        self.assertNotEqual(run.returncode, 0)
        self.assertIn(caught.exception.message, run.stderr)
        self.assertIn("bone_fit", caught.exception.message)
        # From Python the place is the keyword argument, not the CLI's option.
        self.assertEqual(caught.exception.pointer, "strategy")
        self.assertNotIn("--strategy", str(caught.exception))
        self.assertIn("--strategy", run.stderr)
        with self.assertRaises(autorig.Error):
            autorig.rigid_skin(mesh, rig, review_threshold=1.5)
        # An output that cannot be written: autorig.OutputError, a kind of autorig.Error.
        with tempfile.TemporaryDirectory() as tmp:
            blocker = os.path.join(tmp, "file")
            support.write_text(blocker, "x")
            target = os.path.join(blocker, "out.glb")
            with self.assertRaises(autorig.OutputError) as caught:
                autorig.rigid_skin(mesh, rig).write_glb(target)
            self.assertIsInstance(caught.exception, autorig.Error)
            message = support.cli_error("skin", "--rig", os.path.join(support.CONFIGS, "biped.json"), "--guides",
                                        os.path.join(support.CONFIGS, "biped.guides.json"),
                                        "--mesh", support.PIECES_OBJ, "-o", target)
            self.assertEqual(str(caught.exception).split(":")[0], message.split(":")[0])
            self.assertFalse(os.path.exists(target))

    def test_arrays_without_numpy_raise_an_import_error_naming_the_value(self):
        # A Python where numpy cannot be imported: skinning works, and only the values that are
        # numpy arrays fail, each with an ImportError that names it and says what to install.
        code = textwrap.dedent("""
            import sys
            sys.modules["numpy"] = None
            import autorig
            rig = autorig.load_rig(sys.argv[1], sys.argv[2])
            result = autorig.rigid_skin(autorig.read_mesh(sys.argv[3]), rig)
            print("weights", len(result.vertex_weights()))
            for name in ("vertex_joints", "shell_joints"):
                try:
                    getattr(result, name)
                    print(name, "returned")
                except ImportError as e:
                    print(type(e).__name__, e)
            """)
        run = subprocess.run([sys.executable, "-B", "-c", code, os.path.join(support.CONFIGS, "biped.json"),
                              os.path.join(support.CONFIGS, "biped.guides.json"), support.PIECES_OBJ],
                             capture_output=True, text=True)
        self.assertEqual(run.returncode, 0, run.stderr)
        lines = run.stdout.splitlines()
        self.assertEqual(lines[0], "weights 16")
        for line, name in zip(lines[1:], ("vertex_joints", "shell_joints")):
            self.assertTrue(line.startswith("ImportError SkinResult.%s is a numpy array, and numpy cannot be "
                                            "imported" % name), line)
            self.assertIn("install numpy (Debian: apt install python3-numpy)", line)
        self.assertEqual(len(lines), 3, run.stdout)


if __name__ == "__main__":
    unittest.main()
