"""The control rig (the skeleton file's "controls" and "drivers" sections): control_plan,
control_commands and constraint_plan on the biped autorig builds (pure Python), then
build_controls against the fake `maya` package, which records every call. Real Maya is not
involved: this shows which commands the bridge sends, not what Maya makes of them."""
import copy
import json
import math
import os
import unittest

import support

support.use_fake_maya()
import autorig_maya as am  # noqa: E402
from maya import _scene  # noqa: E402


def build_skeleton(test, name):
    """`autorig build configs/NAME.json` run by the test: the skeleton file as a dict."""
    support.need_cli(test)
    out = os.path.join(support.fresh_dir(test), name + ".json")
    support.run_cli(["build", os.path.join(support.SOURCE_DIR, "configs", name + ".json"), "--guides",
                     os.path.join(support.SOURCE_DIR, "configs", name + ".guides.json"), "-o", out],
                    support.SOURCE_DIR)
    with open(out) as f:
        return json.load(f)


def ids(data):
    return [j["id"] for j in data["joints"]]


class BipedPlan(unittest.TestCase):
    def setUp(self):
        self.data = build_skeleton(self, "biped")
        self.names = ids(self.data)  # the biped's IDs are Maya names already
        self.plan = am.control_plan(self.data, joint_names=self.names)
        self.commands = am.constraint_plan(self.data, joint_names=self.names)

    def named(self, command):
        return [c for c in self.commands if c[0] == command]

    def test_one_entry_per_control_parents_first(self):
        self.assertEqual(sorted(c["name"] for c in self.plan),
                         sorted(c["name"] for c in self.data["controls"]))
        seen = set()
        controls = set(c["name"] for c in self.plan)
        for c in self.plan:
            self.assertEqual(c["group"], c["name"] + "_grp")
            if c["parent"] in controls:
                self.assertIn(c["parent"], seen, c["name"])
            seen.add(c["name"])

    def test_rest_transform_colour_and_shape(self):
        by_name = {c["name"]: c for c in self.data["controls"]}
        for c in self.plan:
            source = by_name[c["name"]]
            self.assertEqual(c["translate"], source["position"])
            self.assertEqual(c["rotate"], am.quaternion_to_euler_xyz(source["orientation"]))
            self.assertEqual(c["colour"], source["colour"])
            curve = c["curve"]
            self.assertIn(curve["degree"], (1, 3))
            self.assertEqual(len(curve["knots"]), len(curve["points"]) + curve["degree"] - 1)
            radius = max(math.sqrt(sum(x * x for x in p)) for p in curve["points"])
            self.assertGreater(radius, 0.9 * source["size"], c["name"])
            self.assertLess(radius, 1.5 * source["size"], c["name"])
            if source["shape"] == "circle":
                self.assertTrue(curve["periodic"])
                self.assertEqual(curve["points"][-3:], curve["points"][:3])
                # Square to the bone: the aim axis (x) is 0 on every CV.
                self.assertTrue(all(p[0] == 0 for p in curve["points"]))

    def test_attributes_as_in_the_file(self):
        plan = {c["name"]: c for c in self.plan}
        self.assertEqual(plan["arm_L_settings_ctrl"]["attributes"],
                         [{"name": "ik_fk", "value": 0.0, "min": 0.0, "max": 1.0}])
        self.assertEqual(plan["leg_L_settings_ctrl"]["attributes"],
                         [{"name": "ik_fk", "value": 1.0, "min": 0.0, "max": 1.0}])
        self.assertEqual(plan["head_C_ctrl"]["attributes"],
                         [{"name": "follow", "value": 1.0, "min": 0.0, "max": 1.0}])
        adds = [c for c in am.control_commands(self.plan) if c[0] == "addAttr"]
        self.assertIn(("addAttr", ("arm_L_settings_ctrl",),
                       {"longName": "ik_fk", "attributeType": "double", "defaultValue": 0.0,
                        "keyable": True, "minValue": 0.0, "maxValue": 1.0}), adds)

    def test_every_fk_control_constrains_its_joint(self):
        constraints = self.named("parentConstraint")
        for c in self.data["controls"]:
            for k in c["constraints"]:
                if k["kind"] != "fk":
                    continue
                joint = k["joints"][0]
                mine = [p for p in constraints if p[1] == (c["name"], joint)]
                self.assertEqual(len(mine), 1, c["name"])
                self.assertTrue(mine[0][2]["maintainOffset"])
                self.assertEqual(mine[0][2]["name"], joint + "_parentConstraint")

    def test_ik_handles_with_pole_vectors(self):
        handles = {c[2]["name"]: c[2] for c in self.named("ikHandle")}
        for side in "LR":
            arm = handles["arm_%s_ik_ctrl_ikHandle" % side]
            self.assertEqual((arm["startJoint"], arm["endEffector"], arm["solver"]),
                             ("arm_%s_shoulder" % side, "arm_%s_wrist" % side, "ikRPsolver"))
            leg = handles["leg_%s_ik_ctrl_ikHandle" % side]
            self.assertEqual((leg["startJoint"], leg["endEffector"]),
                             ("leg_%s_hip" % side, "leg_%s_ankle" % side))
            for limb in ("arm", "leg"):
                handle = "%s_%s_ik_ctrl_ikHandle" % (limb, side)
                self.assertIn(("parent", (handle, "%s_%s_ik_ctrl" % (limb, side)), {}), self.commands)
                poles = [c for c in self.named("poleVectorConstraint") if c[1][1] == handle]
                self.assertEqual([c[1][0] for c in poles], ["%s_%s_pole_ctrl" % (limb, side)])

    def test_ik_fk_drives_ik_blend_and_through_reverse_the_fk_weights(self):
        reverse = "arm_L_settings_ctrl_ik_fk_reverse"
        self.assertIn(("connectAttr", ("arm_L_settings_ctrl.ik_fk", "arm_L_ik_ctrl_ikHandle.ikBlend"),
                       {"force": True}), self.commands)
        self.assertEqual([c for c in self.named("createNode") if c[2]["name"] == reverse],
                         [("createNode", ("reverse",), {"name": reverse})])
        self.assertIn(("connectAttr", ("arm_L_settings_ctrl.ik_fk", reverse + ".inputX"), {}), self.commands)
        for joint in ("arm_L_shoulder", "arm_L_elbow", "arm_L_wrist"):
            self.assertIn(("connectAttr", (reverse + ".outputX",
                                           "%s_parentConstraint.%s_fk_ctrlW0" % (joint, joint)),
                           {"force": True}), self.commands)
        # The wrist: FK and IK share one orientConstraint, weighted 1 - ik_fk and ik_fk.
        self.assertIn(("orientConstraint", ("arm_L_wrist_fk_ctrl", "arm_L_ik_ctrl", "arm_L_wrist"),
                       {"maintainOffset": True, "name": "arm_L_wrist_orientConstraint"}), self.commands)
        self.assertIn(("connectAttr", ("arm_L_settings_ctrl.ik_fk",
                                       "arm_L_wrist_orientConstraint.arm_L_ik_ctrlW1"), {"force": True}),
                      self.commands)
        wrist = [c for c in self.named("parentConstraint") if c[1][-1] == "arm_L_wrist"]
        self.assertEqual(wrist[0][2]["skipRotate"], ["x", "y", "z"])

    def test_head_follow_blends_the_neck_and_the_root(self):
        self.assertIn(("parentConstraint", ("neck_C_2", "root_C", "head_C_ctrl_grp"),
                       {"skipTranslate": ["x", "y", "z"], "maintainOffset": True,
                        "name": "head_C_ctrl_space_parentConstraint"}), self.commands)
        self.assertIn(("connectAttr", ("head_C_ctrl.follow", "head_C_ctrl_space_parentConstraint.neck_C_2W0"),
                       {"force": True}), self.commands)
        self.assertIn(("connectAttr", ("head_C_ctrl_follow_reverse.outputX",
                                       "head_C_ctrl_space_parentConstraint.root_CW1"), {"force": True}),
                      self.commands)

    def test_distances_scale_with_the_unit(self):
        plan = am.control_plan(self.data, unit=0.01, joint_names=self.names)
        for a, b in zip(plan, self.plan):
            self.assertEqual(a["translate"], [x * 0.01 for x in b["translate"]])


class Drivers(unittest.TestCase):
    def test_brachurs_twist_and_corrective_joints(self):
        data = build_skeleton(self, "brachur")
        commands = am.constraint_plan(data, joint_names=ids(data))
        self.assertEqual(data["axes"]["aim"], "x")
        at = commands.index(("createNode", ("multiplyDivide",), {"name": "arm_L_forearm_twist_1_twist"}))
        self.assertEqual(commands[at + 1:at + 4], [
            ("connectAttr", ("arm_L_wrist.rotateX", "arm_L_forearm_twist_1_twist.input1X"), {}),
            ("setAttr", ("arm_L_forearm_twist_1_twist.input2X", 0.5), {}),
            ("connectAttr", ("arm_L_forearm_twist_1_twist.outputX", "arm_L_forearm_twist_1.rotateX"),
             {"force": True})])
        at = commands.index(("parentConstraint", ("arm_L_shoulder", "arm_L_clavicle", "arm_L_shoulder_fwd"),
                             {"skipTranslate": ["x", "y", "z"], "maintainOffset": True,
                              "name": "arm_L_shoulder_fwd_parentConstraint"}))
        self.assertEqual(commands[at + 1:at + 3], [
            ("setAttr", ("arm_L_shoulder_fwd_parentConstraint.arm_L_shoulderW0", 0.5), {}),
            ("setAttr", ("arm_L_shoulder_fwd_parentConstraint.arm_L_clavicleW1", 0.5), {})])


SMALL = {
    "format": "autorig-skeleton", "version": 1, "axes": {"aim": "x", "up": "y"},
    "joints": [
        {"id": "a", "parent": None, "position": [0, 0, 0], "orientation": [0, 0, 0, 1],
         "local": {"translation": [0, 0, 0], "rotation": [0, 0, 0, 1]}},
        {"id": "b", "parent": "a", "position": [10, 0, 0], "orientation": [0, 0, 0, 1],
         "local": {"translation": [10, 0, 0], "rotation": [0, 0, 0, 1]}},
        {"id": "c", "parent": "b", "position": [20, 0, 0], "orientation": [0, 0, 0, 1],
         "local": {"translation": [10, 0, 0], "rotation": [0, 0, 0, 1]}},
    ],
    "controls": [
        {"name": "b_fk_ctrl", "kind": "fk", "shape": "circle", "colour": [0.2, 0.4, 1.0], "size": 2.0,
         "position": [10, 0, 0], "orientation": [0, 0, 0, 1], "joint": "b", "parent": {"joint": "a"},
         "constraints": [{"kind": "fk", "joints": ["b"],
                          "weight": {"control": "set_ctrl", "attribute": "ik_fk", "on": 0}}],
         "attributes": []},
        {"name": "set_ctrl", "kind": "settings", "shape": "gear", "colour": [1, 1, 0], "size": 1.0,
         "position": [20, 0, 0], "orientation": [0, 0, 0, 1], "joint": None, "parent": {"control": "b_fk_ctrl"},
         "constraints": [], "attributes": [{"name": "ik_fk", "value": 0.0, "min": 0.0, "max": 1.0, "help": ""}]},
    ],
}


class AgainstFakeMaya(unittest.TestCase):
    def setUp(self):
        _scene.reset([], [], [])
        data = copy.deepcopy(SMALL)
        self.joints = am.create_joints(am.joint_plan(am.read_skeleton_json(data), ids(data)))
        del _scene.scene.calls[:]

    def test_the_calls_in_order(self):
        made = am.build_controls(copy.deepcopy(SMALL), self.joints)
        self.assertEqual(made, ["b_fk_ctrl", "set_ctrl"])
        calls = [(c[0], c[1]) for c in _scene.scene.calls if c[0] != "cmds.rename"]
        self.assertEqual(calls, [
            ("cmds.group", ()), ("cmds.xform", ("b_fk_ctrl_grp",)), ("cmds.curve", ()),
            ("cmds.parent", ("b_fk_ctrl", "b_fk_ctrl_grp")),
            ("cmds.setAttr", ("b_fk_ctrlShape.overrideEnabled", True)),
            ("cmds.setAttr", ("b_fk_ctrlShape.overrideRGBColors", True)),
            ("cmds.setAttr", ("b_fk_ctrlShape.overrideColorRGB", 0.2, 0.4, 1.0)),
            ("cmds.parent", ("b_fk_ctrl_grp", "|a")),
            ("cmds.group", ()), ("cmds.xform", ("set_ctrl_grp",)), ("cmds.curve", ()),
            ("cmds.parent", ("set_ctrl", "set_ctrl_grp")),
            ("cmds.setAttr", ("set_ctrlShape.overrideEnabled", True)),
            ("cmds.setAttr", ("set_ctrlShape.overrideRGBColors", True)),
            ("cmds.setAttr", ("set_ctrlShape.overrideColorRGB", 1.0, 1.0, 0.0)),
            ("cmds.parent", ("set_ctrl_grp", "b_fk_ctrl")),
            ("cmds.addAttr", ("set_ctrl",)),
            ("cmds.parentConstraint", ("b_fk_ctrl", "|a|b")),
            ("cmds.createNode", ("reverse",)),
            ("cmds.connectAttr", ("set_ctrl.ik_fk", "set_ctrl_ik_fk_reverse.inputX")),
            ("cmds.connectAttr", ("set_ctrl_ik_fk_reverse.outputX", "b_parentConstraint.b_fk_ctrlW0")),
            ("cmds.setAttr", ("b_parentConstraint.enableRestPosition", True)),
            ("cmds.setAttr", ("b_parentConstraint.restTranslate", 10.0, 0.0, 0.0)),
            ("cmds.setAttr", ("b_parentConstraint.restRotate", 0.0, 0.0, 0.0)),
        ])
        scene = _scene.scene
        self.assertEqual(scene.find("b_fk_ctrl").parent.name, "b_fk_ctrl_grp")
        self.assertEqual(scene.find("b_fk_ctrl_grp").parent.name, "a")
        self.assertEqual(scene.find("set_ctrl_grp").parent.name, "b_fk_ctrl")
        self.assertEqual(scene.find("b_fk_ctrl_grp").data["world_translate"], (10.0, 0.0, 0.0))
        self.assertEqual(scene.find("b_fk_ctrlShape").kind, "nurbsCurve")
        self.assertEqual(scene.find("set_ctrl").data["attributes"]["ik_fk"]["maxValue"], 1.0)

    def test_a_second_build_uses_the_names_maya_gives(self):
        am.build_controls(copy.deepcopy(SMALL), self.joints)
        made = am.build_controls(copy.deepcopy(SMALL), self.joints)
        self.assertEqual(made, ["b_fk_ctrl1", "set_ctrl1"])
        last = _scene.scene.calls[-4]
        self.assertEqual(last[1], ("set_ctrl_ik_fk_reverse1.outputX", "b_parentConstraint1.b_fk_ctrl1W0"))

    def test_positions_in_the_scenes_unit(self):
        from maya.api import OpenMaya
        OpenMaya.MDistance.ui_per_cm = 0.01
        self.addCleanup(setattr, OpenMaya.MDistance, "ui_per_cm", 1.0)
        am.build_controls(copy.deepcopy(SMALL), self.joints)
        self.assertEqual(_scene.scene.find("b_fk_ctrl_grp").data["world_translate"], (0.1, 0.0, 0.0))

    def test_the_joints_must_exist(self):
        with self.assertRaises(am.AutorigError):
            am.build_controls(copy.deepcopy(SMALL), {"a": "a", "b": "b", "c": "nowhere"})


class BadInput(unittest.TestCase):
    def test_a_missing_joint_names_the_control(self):
        data = copy.deepcopy(SMALL)
        data["controls"][0]["constraints"][0]["joints"] = ["no_such_joint"]
        for plan in (am.control_plan, am.constraint_plan):
            with self.assertRaises(am.AutorigError) as caught:
                plan(data, joint_names=ids(data))
            self.assertIn("b_fk_ctrl", str(caught.exception))
            self.assertIn("no_such_joint", str(caught.exception))

    def test_a_missing_switch_attribute_and_a_bad_parent(self):
        data = copy.deepcopy(SMALL)
        data["controls"][0]["constraints"][0]["weight"]["attribute"] = "lasso"
        with self.assertRaisesRegex(am.AutorigError, "b_fk_ctrl: switch set_ctrl.lasso"):
            am.constraint_plan(data, joint_names=ids(data))
        data = copy.deepcopy(SMALL)
        data["controls"][1]["parent"] = {"joint": "gone"}
        with self.assertRaisesRegex(am.AutorigError, "set_ctrl: parent 'gone'"):
            am.control_plan(data, joint_names=ids(data))


class RigSelectedWithControls(unittest.TestCase):
    def test_controls_after_the_joints_through_the_cli(self):
        support.need_cli(self)
        points, counts, connects = support.boxes_mesh()
        _scene.reset(points, counts, connects)
        result = am.rig_selected(support.TEMPLATE, guides=support.GUIDES, use_module=False,
                                 autorig_cli=support.CLI, controls=True)
        self.assertIn("arm_L_ik_ctrl", result["controls"])
        names = [c[0] for c in _scene.scene.calls]
        self.assertLess(names.index("cmds.skinCluster"), names.index("cmds.curve"))
        self.assertEqual(names[-1], "cmds.undoInfo")  # inside the one undo chunk
        handle = _scene.scene.find("arm_L_ik_ctrl_ikHandle")
        self.assertEqual(handle.parent.name, "arm_L_ik_ctrl")

if __name__ == "__main__":
    unittest.main()
