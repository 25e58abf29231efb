"""autorig.rigid_skin on positions and faces gives the CLI's weights, report and skeleton on the same
mesh: the example creature's OBJ and tests/data's pieces.obj read by the test itself (so the module
gets plain lists and arrays, as from a DCC), and every shared .glb model re-skinned against its own
skeleton, for every strategy."""

import os
import tempfile
import unittest

import numpy

import autorig
import support


class ParityCase(unittest.TestCase):
    def assert_same_weights(self, result, cli_weights, vertex_count):
        self.assertEqual(result.vertex_count, vertex_count)
        self.assertEqual(cli_weights["vertex_count"], vertex_count)
        # Weight for weight: every vertex, every (joint, weight).
        ours = [sorted(v) for v in result.vertex_weights()]
        theirs = support.per_vertex(cli_weights)
        self.assertEqual(len(ours), len(theirs))
        for v, (a, b) in enumerate(zip(ours, theirs)):
            self.assertEqual([j for j, _ in a], [j for j, _ in b], f"vertex {v}")
            for (_, wa), (_, wb) in zip(a, b):
                self.assertAlmostEqual(wa, wb, places=6, msg=f"vertex {v}")
            self.assertTrue(a, f"vertex {v} has no weight")
        # And the JSON document as a whole.
        self.assertEqual(result.weights(), cli_weights)


    def check_skinned_file(self, model, skinned, strategy=None):
        """rigid_skin on a skinned file's positions and faces (arrays, its objects kept apart as the
        reader does) against `autorig skin FILE`: weights, report and the reader's warnings."""
        mesh = skinned.mesh
        cli_w, cli_r, _, stderr = support.cli_skin([model], strategy=strategy)
        result = autorig.rigid_skin(mesh.positions, mesh.face_vertices, skinned.rig, strategy=strategy,
                                    face_sizes=mesh.face_sizes, objects=mesh.objects, name=model)
        self.assert_same_weights(result, cli_w, mesh.vertex_count)
        self.assertEqual(result.report(), cli_r)
        self.assertEqual(sorted(skinned.warnings), sorted(support.cli_warnings(stderr)))
        return result

    def assert_same_bytes(self, a, b):
        with open(a, "rb") as fa, open(b, "rb") as fb:
            self.assertEqual(fa.read(), fb.read(), f"{a} and {b} differ")


class TestObjParity(ParityCase):
    def check_obj(self, obj, rig_args, rig, strategies):
        positions, faces, objects = support.read_obj(obj)
        self.assertTrue(any(len(f) > 3 for f in faces) or len(faces) > 0)
        for strategy in strategies:
            with self.subTest(mesh=os.path.basename(obj), strategy=strategy):
                cli_w, cli_r, cli_s, _ = support.cli_skin(rig_args, mesh=obj, strategy=strategy)
                # Lists straight from the file (n-gons as lists of lists).
                result = autorig.rigid_skin(positions, faces, rig, strategy=strategy, objects=objects, name=obj)
                self.assertEqual(result.strategy, strategy)
                self.assert_same_weights(result, cli_w, len(positions))
                self.assertEqual(result.report(), cli_r)
                self.assertEqual(result.skeleton(), cli_s)
                # The same mesh as numpy arrays: positions (n, 3) float64, faces flat + sizes.
                flat = numpy.array([i for f in faces for i in f], dtype=numpy.int64)
                sizes = numpy.array([len(f) for f in faces], dtype=numpy.int32)
                again = autorig.rigid_skin(numpy.array(positions, dtype=numpy.float64), flat, rig,
                                           strategy=strategy, face_sizes=sizes,
                                           objects=None if objects is None else numpy.array(objects), name=obj)
                self.assertEqual(again.weights(), cli_w)
                self.assertEqual(again.report(), cli_r)

    def test_example_creature(self):
        obj = support.example_obj()
        if obj is None:
            self.skipTest("the example creature was not made (make_example)")
        rig = autorig.load_rig(support.BRACHUR, support.BRACHUR_GUIDES)
        names = [s["name"] for s in autorig.strategies()]
        self.check_obj(obj, ["--rig", support.BRACHUR, "--guides", support.BRACHUR_GUIDES], rig, names)
        positions, faces, _ = support.read_obj(obj)
        print(f"example creature: {len(positions)} vertices, {len(faces)} faces, "
              f"{len(autorig.find_shells(positions, faces))} shells, strategies {names}: "
              "weights equal to the CLI's")

    def test_pieces_obj(self):
        # Two objects, a quad, a pentagon, a repeated index, a vertex no face uses.
        rig = autorig.load_rig(os.path.join(support.CONFIGS, "biped.json"),
                               os.path.join(support.CONFIGS, "biped.guides.json"))
        args = ["--rig", os.path.join(support.CONFIGS, "biped.json"),
                "--guides", os.path.join(support.CONFIGS, "biped.guides.json")]
        self.check_obj(support.PIECES_OBJ, args, rig, [s["name"] for s in autorig.strategies()])


class TestGltfParity(ParityCase):
    def test_shared_models(self):
        models = support.shared_models(".glb")
        if not models:
            self.skipTest("no shared models in " + support.SHARED_DIR)
        names = [s["name"] for s in autorig.strategies()]
        for model in models:
            gltf = autorig.read_skinned_gltf(model)
            mesh = gltf.mesh
            positions = mesh.positions  # numpy (n, 3) float32
            self.assertEqual(positions.shape, (mesh.vertex_count, 3))
            for strategy in names:
                with self.subTest(model=os.path.basename(model), strategy=strategy):
                    self.check_skinned_file(model, gltf, strategy)
            # The re-skinned file: the same bytes as the CLI's.
            with tempfile.TemporaryDirectory() as tmp:
                ours, theirs = os.path.join(tmp, "py.glb"), os.path.join(tmp, "cli.glb")
                gltf.write_reskinned(autorig.rigid_skin(gltf.mesh, gltf.rig), ours)
                run = support.run_cli("skin", model, "-o", theirs)
                self.assertEqual(run.returncode, 0, run.stderr)
                self.assert_same_bytes(ours, theirs)
            print(f"{os.path.basename(model)}: {mesh.vertex_count} vertices, "
                  f"{len(autorig.find_shells(mesh))} shells, {len(gltf.rig)} joints: weights equal to the CLI's "
                  f"for {len(names)} strategies")


class TestFbxParity(ParityCase):
    def test_shared_fbx_models(self):
        models = support.shared_models(".fbx")
        if not models:
            self.skipTest("no shared .fbx models in " + support.SHARED_DIR)
        for model in models:
            skinned = autorig.read_skinned_file(model)
            mesh = skinned.mesh
            result = self.check_skinned_file(model, skinned)
            with tempfile.TemporaryDirectory() as tmp:
                ours, theirs = os.path.join(tmp, "py.glb"), os.path.join(tmp, "cli.glb")
                # An FBX is never re-written; the new .glb is the CLI's, byte for byte.
                with self.assertRaises(autorig.Error) as refused:
                    skinned.write_reskinned(result, ours)
                self.assertIn("write_glb", str(refused.exception))
                self.assertFalse(os.path.exists(ours))
                result.write_glb(ours)
                run = support.run_cli("skin", model, "-o", theirs)
                self.assertEqual(run.returncode, 0, run.stderr)
                self.assert_same_bytes(ours, theirs)
            print(f"{os.path.basename(model)}: {mesh.vertex_count} vertices, {len(result.shells)} shells, "
                  f"{len(skinned.rig)} joints: weights, report and .glb equal to the CLI's")


class TestWrittenGlb(unittest.TestCase):
    def test_write_glb_is_the_clis_file(self):
        obj = support.example_obj() or support.PIECES_OBJ
        mesh = autorig.read_mesh(obj)
        rig = autorig.load_rig(support.BRACHUR, support.BRACHUR_GUIDES)
        with tempfile.TemporaryDirectory() as tmp:
            ours, theirs = os.path.join(tmp, "py.glb"), os.path.join(tmp, "cli.glb")
            autorig.rigid_skin(mesh, rig).write_glb(ours)
            run = support.run_cli("skin", "--rig", support.BRACHUR, "--guides", support.BRACHUR_GUIDES,
                                  "--mesh", obj, "-o", theirs)
            self.assertEqual(run.returncode, 0, run.stderr)
            ParityCase.assert_same_bytes(self, ours, theirs)
            back = autorig.read_skinned_gltf(ours)
            self.assertEqual(back.mesh.vertex_count, mesh.vertex_count)
            self.assertEqual(back.rig.joint_names, rig.joint_names)


if __name__ == "__main__":
    unittest.main()
