"""rig_selected() through the real `autorig` Python module (bridges/python; CTest gives its folder
in AUTORIG_PYTHON_MODULE_DIR and runs this with the Python it is built for), against the fake
`maya` package, each run next to the same run through the CLI on the same scene: the one
setWeights call's vertex-count x influence-count array is the CLI path's, value for value; the
summary printed and the report returned are the CLI's (the mesh named by its Maya shape instead of
the temporary OBJ); mode= reaches the module, whose smooth weights (several per vertex) are set
as the CLI path sets them; a broken template raises AutorigError with the CLI's message and creates
nothing. Skipped when the module's folder is not given."""
import contextlib
import io
import json
import os
import subprocess
import sys
import unittest

import support

support.use_fake_maya()
import autorig_maya as am  # noqa: E402
from maya import _scene  # noqa: E402

MODULE_DIR = os.environ.get("AUTORIG_PYTHON_MODULE_DIR")
EXAMPLE_DIR = os.environ.get("AUTORIG_EXAMPLE_DIR")
SHAPE = "|body|bodyShape"
autorig = None


def setUpModule():
    global autorig
    if not MODULE_DIR:
        raise unittest.SkipTest("AUTORIG_PYTHON_MODULE_DIR is not set (CTest sets it to the folder of "
                                "the autorig module when bridges/python is built)")
    support.need_cli(None)
    sys.path.insert(0, MODULE_DIR)
    import autorig as module
    if not os.path.abspath(module.__file__).startswith(os.path.abspath(MODULE_DIR) + os.sep):
        raise RuntimeError("`import autorig` found %s, not the module in %s" % (module.__file__, MODULE_DIR))
    autorig = module


def reversed_order(paths):
    return list(reversed(paths))


def sparse_index(position, count):
    return 3 * position + 2  # logical indices that are not 0..J-1


def without_written_files(text, folder):
    """The CLI's output without the "  weights -> FILE" lines of the files it wrote in `folder`."""
    return "".join(l for l in text.splitlines(True) if not l.rstrip("\n").endswith(tuple(
        os.path.join(folder, f) for f in ("mesh.weights.xml", "mesh.report.json", "mesh.skeleton.json"))))


class ThroughTheModule(unittest.TestCase):
    def setUp(self):
        self.dir = support.fresh_dir(self)

    def run_bridge(self, mesh, use_module, template=support.TEMPLATE, **options):
        """rig_selected on a new scene holding `mesh` (the fake skinCluster orders and numbers its
        influences its own way): (the result, the setWeights calls, what it printed)."""
        _scene.reset(*mesh, influence_order=reversed_order, index_of=sparse_index)
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            if use_module:  # a CLI that does not exist: only the module can do the work
                result = am.rig_selected(template, guides=support.GUIDES, use_module=True,
                                         autorig_cli=os.path.join(self.dir, "no-such-autorig"), **options)
            else:
                result = am.rig_selected(template, guides=support.GUIDES, use_module=False,
                                         autorig_cli=support.CLI, work_dir=os.path.join(self.dir, "cli"),
                                         **options)
        sets = [c for c in _scene.scene.calls if c[0] == "MFnSkinCluster.setWeights"]
        return result, sets, printed.getvalue()

    def assert_same_as_the_cli(self, mesh, joints, **options):
        n = len(mesh[0])
        module, module_sets, module_printed = self.run_bridge(mesh, True, **options)
        cli, cli_sets, _ = self.run_bridge(mesh, False, **options)
        self.assertEqual(len(module_sets), 1, "all weights in one call")
        self.assertEqual(len(cli_sets), 1)
        _, skin, shape, components, influences, values, normalize = module_sets[0]
        self.assertEqual((skin, shape, components, influences, normalize), cli_sets[0][1:5] + cli_sets[0][6:])
        self.assertEqual(components, list(range(n)))
        self.assertEqual(len(influences), joints)
        self.assertEqual(len(values), n * joints)
        cli_values = cli_sets[0][5]
        if values != cli_values:  # not assertEqual: its diff of millions of numbers would not end
            first = next(i for i, (a, b) in enumerate(zip(values, cli_values)) if a != b)
            self.fail("vertex %d, influence %d: %r through the module, %r through the CLI"
                      % (first // joints, first % joints, values[first], cli_values[first]))
        # Rigid: n values of 1.0 (every vertex has a weight, dense_weights checks), the rest 0.
        self.assertEqual(sum(1 for w in values if w != 0.0), n)
        self.assertEqual(sum(values), float(n))

        # The same joints, the same report and summary; the mesh is named by its Maya shape.
        self.assertEqual(module["joints"], cli["joints"])
        obj = os.path.join(self.dir, "cli", "mesh.obj")
        self.assertEqual(module["report"]["mesh"], SHAPE)
        self.assertEqual(json.dumps(module["report"]),
                         json.dumps(cli["report"]).replace(json.dumps(obj), json.dumps(SHAPE)))
        cli_summary = without_written_files(cli["summary"], os.path.join(self.dir, "cli"))
        self.assertEqual(module["summary"], cli_summary.replace(obj, SHAPE))
        self.assertEqual(module_printed, module["summary"])
        return module

    def test_boxes(self):
        # 16 vertices (two boxes) on Brachur's 123 joints: 1968 values.
        result = self.assert_same_as_the_cli(support.boxes_mesh(), 123, strategy="u_direction")
        self.assertEqual(result["report"]["strategy"], "u_direction")
        self.assertTrue(result["summary"].startswith(
            "skinned %s: 16 vertices, 2 shells, 123 joints (brachur), strategy u_direction\n" % SHAPE),
            result["summary"])

    def test_example_creature_with_flagged_shells_and_overrides(self):
        obj = os.path.join(EXAMPLE_DIR or "", "brachur_mesh.obj")
        if not (EXAMPLE_DIR and os.path.isfile(obj)):
            self.skipTest("AUTORIG_EXAMPLE_DIR has no brachur_mesh.obj (the CTest fixture makes it)")
        mesh = support.read_obj(obj)
        points, counts, connects = mesh
        # Move shell 0 to another joint, and one override that matches no shell (a warning).
        rig = autorig.load_rig(support.TEMPLATE, support.GUIDES)
        shell = autorig.rigid_skin(points, connects, rig, face_sizes=counts).report()["shells"][0]
        other = next(j for j in rig.joint_names if j != shell["joint"])
        overrides = os.path.join(self.dir, "overrides.json")
        with open(overrides, "w") as f:
            json.dump({"overrides": [
                {"shell": {"center": shell["center"], "vertices": shell["welded_vertices"]}, "joint": other},
                {"shell": {"center": [1e6, 1e6, 1e6], "vertices": 3}, "joint": other}]}, f)
        # 32759 vertices on 123 joints: 4029357 values.
        result = self.assert_same_as_the_cli(mesh, 123, review_threshold=0.9, overrides=overrides)
        report = result["report"]
        self.assertEqual(report["summary"]["vertices"], 32759)
        self.assertEqual(report["summary"]["shells"], 236)
        self.assertEqual(report["shells"][0]["joint"], other)
        self.assertTrue(report["shells"][0]["overridden"])
        self.assertGreater(len(report["flagged"]), 0)
        lines = result["summary"].splitlines()
        self.assertIn("1 shell set by overrides", lines)
        self.assertIn("%d shells flagged for review:" % len(report["flagged"]), lines)
        self.assertEqual(len([l for l in lines if l.startswith("  shell ")]), len(report["flagged"]))
        self.assertEqual(len([l for l in lines if l.startswith("autorig: warning: ")]), 1)

    def test_mode_reaches_the_module_and_every_influence_is_set(self):
        # A tube round the spine: smooth blends it over the spine's joints; the module's one
        # setWeights array is the CLI path's (to the deformerWeights file's 6 decimals).
        mesh = support.spine_tube_mesh()
        n = len(mesh[0])
        for mode in ("smooth", "rigid"):
            with self.subTest(mode=mode):
                module, module_sets, _ = self.run_bridge(mesh, True, mode=mode)
                cli, cli_sets, _ = self.run_bridge(mesh, False, mode=mode)
                self.assertEqual([s["treatment"] for s in module["report"]["shells"]], [mode])
                self.assertEqual([s["treatment"] for s in cli["report"]["shells"]], [mode])
                self.assertEqual(module["summary"].count("1 shell smooth"), 1 if mode == "smooth" else 0)
                values, cli_values = module_sets[0][5], cli_sets[0][5]
                self.assertEqual(module_sets[0][4], cli_sets[0][4], "the same influences")
                self.assertEqual(len(values), len(cli_values))
                worst = max(abs(a - b) for a, b in zip(values, cli_values))
                self.assertLess(worst, 1e-6)
                count = len(values) // n
                per_vertex = [sum(1 for w in values[v * count:(v + 1) * count] if w != 0.0)
                              for v in range(n)]
                if mode == "rigid":
                    self.assertEqual(per_vertex, [1] * n)
                else:
                    self.assertGreater(sum(1 for c in per_vertex if c > 1), n // 2)
                    self.assertLessEqual(max(per_vertex), 4)
                for v in range(n):
                    self.assertAlmostEqual(sum(values[v * count:(v + 1) * count]), 1.0, delta=1e-5)

    def test_a_broken_template_raises_the_clis_message(self):
        template = os.path.join(support.SOURCE_DIR, "tests", "data", "bad", "unknown_type.json")
        obj = os.path.join(self.dir, "boxes.obj")
        support.write_reference_obj(obj, *support.boxes_mesh())
        run = subprocess.run([support.CLI, "rig", template, "--mesh", obj, "-o", os.path.join(self.dir, "w.json")],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        self.assertNotEqual(run.returncode, 0)
        prefix = "autorig: error: "
        self.assertTrue(run.stderr.startswith(prefix), run.stderr)
        message = run.stderr[len(prefix):].rstrip("\n")
        self.assertIn("unknown_type.json", message)
        for use_module in (True, False):
            with self.subTest(use_module=use_module):
                with self.assertRaises(am.AutorigError) as caught:
                    self.run_bridge(support.boxes_mesh(), use_module, template=template)
                self.assertEqual(str(caught.exception), message)
                if use_module:
                    self.assertIsInstance(caught.exception.__cause__, autorig.Error)
                self.assertEqual([n for n in _scene.scene.nodes if n.kind == "joint"], [], "nothing created")
                self.assertEqual([c for c in _scene.scene.calls if c[0] == "cmds.skinCluster"], [])


if __name__ == "__main__":
    unittest.main()
