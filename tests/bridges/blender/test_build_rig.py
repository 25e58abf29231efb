"""The Blender add-on's control rig (autorig_blender.build_rig), run headless:

    blender -b --factory-startup --python-exit-code 1 --python test_build_rig.py -- \
        --addon-dir bridges/blender --module-dir build/bridges/python --source-dir . \
        [--templates biped brachur quadruped] [--skeleton-dir DIR] [--example-dir DIR]

Each template is built from configs/NAME.json + configs/NAME.guides.json through the autorig module
(or, with --skeleton-dir, from the skeleton file DIR/NAME.json). Checks, per template:
  rest     building changes nothing: every deform bone's pose is its rest pose;
  ik       each IK control, moved 20% of its chain's length toward the chain's first joint (switch at
           1), brings the tip there; the joint it bends at (elbow, knee) stays in the plane (first joint, tip, pole);
  fk       rotating an FK control (switch at 0) moves only its joint, the joints below it and the
           joints the skeleton's drivers tie to those; its own joint turns;
  switch   at rest, the switch from 0 to 1 does not move the tip;
  switch match  switch_ik_fk at a pose where IK and FK disagree (FK controls turned, to IK; the IK
           control moved, to FK; back to IK) keeps every joint of the chain in place and every
           bone of the chain (tip included) turned as it was;
  switch operator  the pose-mode operator "autorig: Switch IK/FK" toggles a limb the same way;
  controls every control is a non-deform bone with a custom shape, a bone group and its attributes;
  operator the panel's operator builds the rig from the scene settings.
With --example-dir (make_example's folder), the Brachur's example mesh is skinned to the control rig's
deform bones (skin_mesh_object with armature_object) and posed through the controls, once with every
IK control moved (switches at IK) and FK controls of the body turned, once with the limbs' FK controls
turned (switches at FK):
  skin groups  the vertex groups are deform bones' names, every vertex in one;
  skin moves   the evaluated mesh (Armature modifier) moves more than 1% of the rig size;
  skin rigid   every rigid shell (autorig.find_shells) keeps its inner distances to 1e-5 of the rig size;
  skin rest    back at rest, the mesh is where it was.
Prints one line per check and a summary; exits 1 when a check fails."""

import argparse
import math
import os
import sys

import bpy
import numpy
from mathutils import Quaternion, Vector

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
parser = argparse.ArgumentParser()
parser.add_argument("--addon-dir", required=True)
parser.add_argument("--module-dir", required=True)
parser.add_argument("--source-dir", required=True)
parser.add_argument("--templates", nargs="+", default=["biped", "brachur", "quadruped"])
parser.add_argument("--skeleton-dir", default="", help="use DIR/NAME.json skeleton files instead of the module")
parser.add_argument("--example-dir", default="", help="make_example's folder (brachur_mesh.obj): the skin checks")
ARGS = parser.parse_args(argv)
sys.dont_write_bytecode = True

sys.path.insert(0, ARGS.addon_dir)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import addon_utils  # noqa: E402
from blender_test_support import evaluated_world_positions, make_mesh_object, read_obj  # noqa: E402

addon_utils.enable("autorig_blender", default_set=True, handle_error=None)
import autorig_blender  # noqa: E402

results = []  # (template, check, passed, detail)


def check(template, name, passed, detail, count=None):
    """One line per check; a check with nothing to look at (count 0: no IK chain) is skipped."""
    if count == 0:
        print(f"SKIP {template} {name}: nothing to check")
        return True
    results.append((template, name, bool(passed), detail))
    print(f"{'PASS' if passed else 'FAIL'} {template} {name}: {detail}")
    return passed


def reset_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("autorig_blender", default_set=True, handle_error=None)
    bpy.context.preferences.addons["autorig_blender"].preferences.module_dir = ARGS.module_dir


def update():
    bpy.context.view_layer.update()


# ---- the rig as the skeleton describes it

class Rig:
    def __init__(self, arm, skeleton):
        self.arm, self.skeleton = arm, skeleton
        self.pose = arm.pose.bones
        self.controls = {c["name"]: c for c in skeleton["controls"]}
        self.deform = [b.name for b in arm.data.bones if b.use_deform]
        heads = [b.head_local for b in arm.data.bones if b.name in {j["id"] for j in skeleton["joints"]}]
        self.size = max(max(h[i] for h in heads) - min(h[i] for h in heads) for i in range(3)) or 1.0
        self.children = {}
        for j in skeleton["joints"]:
            self.children.setdefault(j["parent"], []).append(j["id"])
        self.driven = {}  # source joint -> joints the skeleton's drivers turn with it
        for d in skeleton.get("drivers", []) or []:
            self.driven.setdefault(d["source"], []).append(d["joint"])

    def reset(self):
        """Rest pose, every attribute at its default."""
        for pb in self.pose:
            pb.location = (0, 0, 0)
            pb.rotation_mode = 'QUATERNION'
            pb.rotation_quaternion = (1, 0, 0, 0)
            pb.scale = (1, 1, 1)
        for c in self.controls.values():
            for a in c["attributes"]:
                self.pose[c["name"]][a["name"]] = float(a["value"])
        self.arm.update_tag()
        update()

    def set_attribute(self, control, attribute, value):
        self.pose[control][attribute] = float(value)
        self.arm.update_tag()  # a property set from Python does not tag the depsgraph itself
        update()

    def points(self, name, rest=False):
        """Head, tail and the end of the X axis of a bone (pose or rest), in armature space."""
        if rest:
            b = self.arm.data.bones[name]
            m, length = b.matrix_local, b.length
        else:
            m, length = self.pose[name].matrix, self.pose[name].bone.length
        head = m.translation
        return [head, head + m.col[1].xyz * length, head + m.col[0].xyz * length]

    def snapshot(self):
        return {n: [p.copy() for p in self.points(n)] for n in self.deform}

    def below(self, joint):
        """The joint, the joints below it, and those the drivers tie to any of them."""
        out, todo = set(), [joint]
        while todo:
            j = todo.pop()
            if j in out:
                continue
            out.add(j)
            todo += self.children.get(j, []) + self.driven.get(j, [])
        return out

    def ik_chains(self):
        for c in self.skeleton["controls"]:
            for k in c["constraints"]:
                if k["kind"] == "ik":
                    yield c, k

    def head(self, name):
        return self.pose[name].head.copy()

    def rest_head(self, name):
        return self.arm.data.bones[name].head_local.copy()

    def chain_length(self, k):
        joints = k["joints"] + [k["tip"]]
        return sum((self.rest_head(a) - self.rest_head(b)).length for a, b in zip(joints, joints[1:]))


def worst_change(before, after, names):
    worst, name = 0.0, None
    for n in names:
        d = max((a - b).length for a, b in zip(before[n], after[n]))
        if d > worst:
            worst, name = d, n
    return worst, name


# ---- checks

def check_rest(t, rig):
    rig.reset()
    worst, name = 0.0, None
    for n in rig.deform:
        d = max((a - b).length for a, b in zip(rig.points(n), rig.points(n, rest=True)))
        if d > worst:
            worst, name = d, n
    check(t, "rest", worst <= 1e-5 * rig.size,
          f"{len(rig.deform)} deform bones, worst pose-rest distance {worst:.2e} ({name}), "
          f"limit {1e-5 * rig.size:.2e}")


def check_ik(t, rig):
    worst_reach, worst_plane, count = 0.0, 0.0, 0
    for c, k in rig.ik_chains():
        rig.reset()
        w = k.get("weight")
        if w:
            rig.set_attribute(w["control"], w["attribute"], 1.0 if w.get("on", 1) else 0.0)
        length = rig.chain_length(k)
        first, tip = rig.rest_head(k["joints"][0]), rig.rest_head(k["tip"])
        rest_off = {}  # how far each middle joint is from the pole plane at rest (the template's own pose)
        if k.get("pole"):
            a, b, p = first, tip, rig.rest_head(k["pole"])
            normal = (b - a).cross(p - a).normalized()
            rest_off = {j: abs((rig.rest_head(j) - a).dot(normal)) / length for j in k["joints"][1:]}
        # The joint the chain bends at, which the pole is placed from: the elbow or knee (the
        # middle bone's joint: the second of two bones, the second of a quadruped leg's three).
        bend = k["joints"][len(k["joints"]) // 2] if len(k["joints"]) == 2 else k["joints"][1]
        target = rig.head(c["name"]) + (first - tip).normalized() * 0.2 * length
        pb = rig.pose[c["name"]]
        m = pb.matrix.copy()
        m.translation = target
        pb.matrix = m
        update()
        reach = (rig.head(k["tip"]) - target).length / length
        worst_reach = max(worst_reach, reach)
        if reach > 0.01:
            print(f"  {c['name']}: tip {reach:.2%} of the chain's length from the target")
        if k.get("pole") and len(k["joints"]) >= 2:
            a, b, p = rig.head(k["joints"][0]), rig.head(k["tip"]), rig.head(k["pole"])
            normal = (b - a).cross(p - a).normalized()
            for j in [bend]:
                off = abs((rig.head(j) - a).dot(normal)) / length
                worst_plane = max(worst_plane, off)
                if off > 0.01:
                    print(f"  {c['name']}: {j} {off:.2%} of the chain's length off the pole plane "
                          f"({rest_off[j]:.2%} at rest, in the template's own pose)")
        count += 1
    check(t, "ik reach", worst_reach <= 0.01,
          f"{count} IK controls, worst tip distance {worst_reach:.3%} of the chain length (limit 1%)", count)
    check(t, "ik pole plane", worst_plane <= 0.01,
          f"{count} IK chains, worst distance of the bending joint from the pole plane {worst_plane:.3%} (limit 1%)", count)


def check_fk(t, rig):
    bad, count, still = [], 0, []
    axis = Vector((0.3, 1.0, 0.5)).normalized()
    for c in rig.skeleton["controls"]:
        fks = [k for k in c["constraints"] if k["kind"] == "fk"]
        if not fks:
            continue
        rig.reset()
        for k in fks:
            if k.get("weight"):
                w = k["weight"]
                rig.set_attribute(w["control"], w["attribute"], 0.0 if w.get("on", 1) == 0 else 1.0)
        before = rig.snapshot()
        rig.pose[c["name"]].rotation_quaternion = Quaternion(axis, math.radians(30))
        update()
        after = rig.snapshot()
        allowed = set()
        for k in fks:
            for j in k["joints"]:
                allowed |= rig.below(j)
        others = [n for n in rig.deform if n not in allowed]
        worst, name = worst_change(before, after, others)
        if worst > 1e-5 * rig.size:
            bad.append(f"{c['name']} moved {name} by {worst:.2e}")
        own = [j for k in fks for j in k["joints"] if j in before]
        turned = [j for j in own if worst_change(before, after, [j])[0] > 1e-3 * rig.size]
        if len(turned) < len(own):
            still.append(c["name"])
        count += 1
    for line in bad[:5]:
        print("  " + line)
    check(t, "fk only below", not bad,
          f"{count} FK controls turned 30 degrees, {len(bad)} moved a deform bone outside their joint's branch", count)
    check(t, "fk own joint", not still,
          f"{count - len(still)} of {count} FK controls turn their own joint" +
          (f" (not: {', '.join(still[:5])})" if still else ""), count)


def check_switch(t, rig):
    worst, count = 0.0, 0
    for c, k in rig.ik_chains():
        w = k.get("weight")
        if not w:
            continue
        rig.reset()
        rig.set_attribute(w["control"], w["attribute"], 0.0)
        fk_tip = rig.head(k["tip"])
        fk_pose = {j: rig.points(j) for j in k["joints"] + [k["tip"]]}
        rig.set_attribute(w["control"], w["attribute"], 1.0)
        length = rig.chain_length(k)
        d = (rig.head(k["tip"]) - fk_tip).length / length
        d = max([d] + [max((a - b).length for a, b in zip(fk_pose[j], rig.points(j))) / length for j in fk_pose])
        worst = max(worst, d)
        count += 1
    check(t, "switch no jump", worst <= 1e-4,
          f"{count} IK/FK switches 0 -> 1 at rest, worst chain move {worst:.2e} of the chain length (limit 1e-4)", count)


def switched_limbs(rig):
    """(settings control, its IK control, the IK constraint, FK controls in chain order) per switched limb."""
    out = []
    for c, k in rig.ik_chains():
        w = k.get("weight")
        if not w:
            continue
        fks = {kk["joints"][0]: n["name"] for n in rig.skeleton["controls"] for kk in n["constraints"]
               if kk["kind"] == "fk" and (kk.get("weight") or {}).get("control") == w["control"]}
        chain = [fks[j] for j in k["joints"] + [k["tip"]] if j in fks]
        out.append((w["control"], c, k, chain))
    return out


def turn_between(a, b):
    """The angle between the rotations of two matrices, in degrees."""
    q = a.to_quaternion().rotation_difference(b.to_quaternion())
    return math.degrees(2.0 * math.acos(min(1.0, abs(q.w))))


def chain_jump(rig, k, before):
    """How far the chain's joints moved (of the chain length) and its bones turned (degrees, the
    worst of them, tip included) since `before`."""
    length = rig.chain_length(k)
    moved = max((rig.pose[j].matrix.translation - before[j].translation).length / length for j in before)
    return moved, max(turn_between(before[j], rig.pose[j].matrix) for j in before)


FK_TURNS = [((1.0, 0.2, 0.3), 30), ((0.2, 0.3, 1.0), 35), ((0.4, 1.0, 0.2), 25), ((0.7, 0.1, 0.7), 20)]


def check_switch_match(t, rig):
    """switch_ik_fk where FK and IK disagree, per switched limb: FK controls turned 20-40 degrees about
    different axes, switched to IK; the IK control moved and turned, switched to FK; then back to IK
    (a pose the IK made). Each time every joint of the chain keeps its place (1e-3 of the chain
    length) and every bone of the chain, tip included, its rotation (0.5 degree): also a chain of
    three bones (a quadruped's leg) from an FK pose bent out of one plane, as the IK solver starts
    from the chain's channels, which switch_ik_fk sets to that pose."""
    steps = (("fk -> ik", 1), ("ik -> fk", 0), ("fk -> ik round trip", 1))
    worst = {label: [0.0, 0.0, 0] for label, _ in steps}
    for settings, c, k, chain in switched_limbs(rig):
        rig.reset()
        rig.set_attribute(settings, "ik_fk", 0.0)
        for name, (axis, degrees) in zip(chain, FK_TURNS):
            rig.pose[name].rotation_quaternion = Quaternion(Vector(axis).normalized(), math.radians(degrees))
        update()
        lines = []
        for label, value in steps:
            if label == "ik -> fk":  # somewhere reachable: 15% of the chain toward its first joint, turned 30 degrees
                pb = rig.pose[c["name"]]
                turn = Quaternion(Vector((0.3, 0.5, 1.0)).normalized(), math.radians(30)).to_matrix().to_4x4()
                m = pb.matrix @ turn
                toward = (rig.head(k["joints"][0]) - rig.head(k["tip"])).normalized()
                m.translation = pb.matrix.translation + toward * 0.15 * rig.chain_length(k)
                pb.matrix = m
                update()
            before = {j: rig.pose[j].matrix.copy() for j in k["joints"] + [k["tip"]]}
            autorig_blender.switch_ik_fk(rig.arm, settings, value)
            moved, turned = chain_jump(rig, k, before)
            if rig.pose[settings]["ik_fk"] != value:
                moved = float("inf")
            w = worst[label]
            worst[label] = [max(w[0], moved), max(w[1], turned), w[2] + 1]
            lines.append(f"{label} {moved:.1e} / {turned:.2f} deg")
        print(f"  {settings} ({len(k['joints'])} bones): " + ", ".join(lines))
    for label, _ in steps:
        moved, turned, count = worst[label]
        check(t, f"switch match {label}", moved <= 1e-3 and turned <= 0.5,
              f"{count} limbs, worst joint move {moved:.2e} of the chain length (limit 1e-3), "
              f"worst bone turn {turned:.2f} degrees (limit 0.5)", count)


def check_switch_operator(t, rig):
    """The pose-mode operator toggles the active control's limb (here from its FK control)."""
    limbs = switched_limbs(rig)
    if not limbs:
        return check(t, "switch operator", True, "", 0)
    settings, c, k, chain = limbs[0]
    rig.reset()
    rig.set_attribute(settings, "ik_fk", 0.0)
    rig.pose[chain[0]].rotation_quaternion = Quaternion(Vector((1.0, 0.2, 0.3)).normalized(), math.radians(30))
    update()
    bpy.context.view_layer.objects.active = rig.arm
    bpy.ops.object.mode_set(mode='POSE')
    rig.arm.data.bones.active = rig.arm.data.bones[chain[0]]
    before = {j: rig.pose[j].matrix.copy() for j in k["joints"] + [k["tip"]]}
    results = [bpy.ops.pose.autorig_switch_ik_fk()]
    to_ik = rig.pose[settings]["ik_fk"]
    rig.arm.data.bones.active = rig.arm.data.bones[settings]
    results.append(bpy.ops.pose.autorig_switch_ik_fk())
    moved, turned = chain_jump(rig, k, before)
    to_fk = rig.pose[settings]["ik_fk"]
    bpy.ops.object.mode_set(mode='OBJECT')
    check(t, "switch operator", results == [{'FINISHED'}] * 2 and (to_ik, to_fk) == (1.0, 0.0)
          and moved <= 1e-3 and turned <= 0.5,
          f"pose.autorig_switch_ik_fk twice on {settings}'s limb: {results}, ik_fk {to_ik:g} then {to_fk:g}, "
          f"chain moved {moved:.1e} of its length, its bones turned up to {turned:.2f} degrees")


def turn_from_rest(rig, name):
    """A bone's pose turn from its rest frame, in degrees."""
    bone = rig.pose[name].bone
    q = bone.matrix_local.to_quaternion().inverted() @ rig.pose[name].matrix.to_quaternion()
    return math.degrees(2.0 * math.acos(min(1.0, abs(q.w))))


def check_drivers(t, rig):
    """Each driver joint takes its weight of its source's turn about the bone (40 degrees through the
    source's FK control, switch at FK)."""
    fk_of = {k["joints"][0]: c for c in rig.skeleton["controls"] for k in c["constraints"] if k["kind"] == "fk"}
    worst, count = 0.0, 0
    for d in rig.skeleton.get("drivers", []) or []:
        c = fk_of.get(d["source"])
        if c is None:
            continue
        rig.reset()
        for k in c["constraints"]:
            if k.get("weight"):
                rig.set_attribute(k["weight"]["control"], k["weight"]["attribute"], 0.0)
        rig.pose[c["name"]].rotation_quaternion = Quaternion((0, 1, 0), math.radians(40))
        update()
        got = turn_from_rest(rig, d["joint"])
        want = d["weight"] * turn_from_rest(rig, d["source"])
        worst = max(worst, abs(got - want))
        count += 1
    check(t, "drivers", worst <= 0.5, f"{count} driver joints turned with their source, worst error {worst:.3f} degrees "
          "(limit 0.5)", count)


def check_follow(t, rig):
    """A head whose follow is 0 keeps its turn when the neck turns; with follow 1 it turns with it."""
    count, bad = 0, []
    for c in rig.skeleton["controls"]:
        for k in c["constraints"]:
            if k["kind"] != "orient" or k["joints"] or not k.get("weight") or not c.get("joint"):
                continue
            parent = c.get("parent") or {}
            moved = [n["name"] for n in rig.skeleton["controls"]
                     if any(kk["kind"] == "fk" and kk["joints"] == [parent.get("joint")] for kk in n["constraints"])]
            if not moved:
                continue
            w = k["weight"]
            turns = []
            for value in (0.0, 1.0):
                rig.reset()
                rig.set_attribute(w["control"], w["attribute"], value)
                rig.pose[moved[0]].rotation_quaternion = Quaternion((0, 0, 1), math.radians(30))
                update()
                turns.append(turn_from_rest(rig, c["joint"]))
            on = int(w.get("on", 1))
            keeps, follows = (turns[0], turns[1]) if on == 0 else (turns[1], turns[0])
            if keeps > 0.01 or abs(follows - 30.0) > 0.5:
                bad.append(f"{c['name']}: {keeps:.2f} / {follows:.2f} degrees")
            count += 1
    check(t, "follow", not bad, f"{count} follow switches: the head keeps its turn at 'no follow', turns with its "
          "parent at 'follow'" + (f"; wrong: {bad}" if bad else ""), count)


def check_controls(t, rig):
    problems = []
    for c in rig.skeleton["controls"]:
        bone = rig.arm.data.bones.get(c["name"])
        if bone is None:
            problems.append(f"{c['name']} has no bone")
            continue
        pb = rig.pose[c["name"]]
        if bone.use_deform or pb.custom_shape is None or pb.bone_group is None:
            problems.append(f"{c['name']}: deform {bone.use_deform}, shape {pb.custom_shape}, group {pb.bone_group}")
        elif any(abs(a - b) > 1e-2 for a, b in zip(pb.bone_group.colors.normal, c["colour"])):
            problems.append(f"{c['name']}: colour {tuple(pb.bone_group.colors.normal)}, expected {c['colour']}")
        if abs(bone.length - c["size"]) > 1e-4 * max(c["size"], 1.0):
            problems.append(f"{c['name']}: length {bone.length}, size {c['size']}")
        for a in c["attributes"]:
            if a["name"] not in pb.keys():
                problems.append(f"{c['name']} lacks the attribute {a['name']}")
                continue
            ui = pb.id_properties_ui(a["name"]).as_dict()
            if abs(ui["min"] - a["min"]) > 1e-9 or abs(ui["max"] - a["max"]) > 1e-9:
                problems.append(f"{c['name']}[{a['name']}]: range {ui['min']}..{ui['max']}")
        parent = c.get("parent")
        if parent:
            want = parent.get("control") or parent.get("joint")
            got = bone.parent
            while got is not None and got.name.endswith(".space"):  # a follow's parent-space bone
                got = got.parent
            if got is None or got.name != want:
                problems.append(f"{c['name']}: parent {got.name if got else None}, expected {want}")
    for p in problems[:5]:
        print("  " + p)
    check(t, "controls", not problems,
          f"{len(rig.skeleton['controls'])} controls: bones, shapes, colours, sizes, attributes, parents"
          + ("" if not problems else f"; {len(problems)} problems"))


# ---- the example creature skinned to the control rig

def sample_pairs(members, rng, limit=300):
    """Vertex pairs inside a shell: all of them for a small shell, else a random sample."""
    k = len(members)
    if k * (k - 1) // 2 <= limit:
        i, j = numpy.triu_indices(k, 1)
    else:
        i, j = rng.integers(0, k, limit), rng.integers(0, k, limit)
    return members[i], members[j]


def pose_ik(rig):
    """Switches at IK, every IK control moved 20% of its chain toward the chain's first joint, and
    every third unswitched FK control of the body (spine, neck, head, tail, claws, fingers) turned."""
    rig.reset()
    moved = 0
    for c, k in rig.ik_chains():
        w = k.get("weight")
        if w:
            rig.pose[w["control"]][w["attribute"]] = 1.0 if w.get("on", 1) else 0.0
        first, tip = rig.rest_head(k["joints"][0]), rig.rest_head(k["tip"])
        pb = rig.pose[c["name"]]
        m = pb.matrix.copy()
        m.translation = m.translation + (first - tip).normalized() * 0.2 * rig.chain_length(k)
        pb.matrix = m
        moved += 1
    rig.arm.update_tag()
    update()
    free = [c["name"] for c in rig.skeleton["controls"]
            if any(k["kind"] == "fk" and not k.get("weight") for k in c["constraints"])
            and c.get("joint") not in ("root_C", "root_C_cog")]
    turned = free[1::3]
    axis = Vector((0.3, 1.0, 0.5)).normalized()
    for name in turned:
        rig.pose[name].rotation_quaternion = Quaternion(axis, math.radians(25))
    update()
    return f"{moved} IK controls moved, {len(turned)} FK controls turned"


def pose_fk(rig):
    """Switches at FK, every other switched FK control (shoulders, elbows, hips ...) turned."""
    rig.reset()
    switched = []
    for c in rig.skeleton["controls"]:
        for k in c["constraints"]:
            if k["kind"] == "fk" and k.get("weight"):
                w = k["weight"]
                rig.pose[w["control"]][w["attribute"]] = 0.0 if w.get("on", 1) == 0 else 1.0
                switched.append(c["name"])
    rig.arm.update_tag()
    update()
    turned = sorted(set(switched))[::2]
    axis = Vector((1.0, 0.2, 0.6)).normalized()
    for name in turned:
        rig.pose[name].rotation_quaternion = Quaternion(axis, math.radians(30))
    update()
    return f"{len(turned)} FK controls turned"


def check_skin(rig, mesh_path):
    """The Brachur's example mesh skinned to the built rig's deform bones deforms under the controls."""
    t = "brachur"
    autorig = autorig_blender.import_autorig(ARGS.module_dir)
    positions, faces = read_obj(mesh_path)
    # The OBJ is Y-up like the template; build_rig turned the template to Blender's Z-up the same way.
    obj = make_mesh_object("brachur", [(x, -z, y) for x, y, z in positions], faces)
    rig.reset()
    _, result = autorig_blender.skin_mesh_object(obj, armature_object=rig.arm, module_dir=ARGS.module_dir)

    deform = set(rig.deform)
    groups = {g.index: g.name for g in obj.vertex_groups}
    strays = sorted(set(groups.values()) - deform)
    ungrouped = sum(1 for v in obj.data.vertices if not any(g.weight > 0 for g in v.groups))
    named = (f"{len(groups)} vertex groups, all deform bones" if not strays
             else f"groups of non-deform bones: {strays[:5]}")
    check(t, "skin groups", groups and not strays and ungrouped == 0,
          f"{named}; {ungrouped} of {len(obj.data.vertices)} vertices in no group")

    # The shells from the mesh itself, in Blender's vertex order; those autorig blended (smooth) are not rigid.
    points, face_vertices, face_sizes = autorig_blender.mesh_arrays(obj.data)
    shells = autorig.find_shells(points, face_vertices, face_sizes)
    smooth = set(int(s) for s in result.smooth_shells)
    rng = numpy.random.default_rng(11)
    pairs = [sample_pairs(numpy.asarray(shells.members(s), dtype=numpy.int64), rng)
             for s in range(len(shells)) if s not in smooth]
    rest = evaluated_world_positions(obj)
    limit = 1e-5 * rig.size

    for label, pose in (("ik pose", pose_ik), ("fk pose", pose_fk)):
        what = pose(rig)
        posed = evaluated_world_positions(obj)
        moved = numpy.linalg.norm(posed - rest, axis=1)
        far = int((moved > 0.01 * rig.size).sum())
        check(t, f"skin moves ({label})", far > 0,
              f"{what}: {far} of {len(moved)} vertices moved more than 1% of the rig size "
              f"(most {moved.max() / rig.size:.1%})")
        worst = max((float(numpy.abs(numpy.linalg.norm(posed[a] - posed[b], axis=1) -
                                     numpy.linalg.norm(rest[a] - rest[b], axis=1)).max())
                     for a, b in pairs if len(a)), default=0.0)
        check(t, f"skin rigid ({label})", worst <= limit,
              f"{len(pairs)} rigid shells ({len(smooth)} smooth left out), worst change of an inner distance "
              f"{worst:.2e} (limit {limit:.2e})")

    rig.reset()
    back = float(numpy.abs(evaluated_world_positions(obj) - rest).max())
    check(t, "skin rest", back <= limit,
          f"back at rest the mesh is within {back:.2e} of where it was (limit {limit:.2e})")


def sources(name):
    config = os.path.join(ARGS.source_dir, "configs", name + ".json")
    guides = os.path.join(ARGS.source_dir, "configs", name + ".guides.json")
    if ARGS.skeleton_dir:
        return os.path.join(ARGS.skeleton_dir, name + ".json"), None
    return config, guides if os.path.isfile(guides) else None


def main():
    reset_scene()
    autorig_blender.import_autorig(ARGS.module_dir)
    for t in ARGS.templates:
        reset_scene()
        path, guides = sources(t)
        skeleton = autorig_blender.load_skeleton(path, guides, ARGS.module_dir)
        if not skeleton.get("controls"):
            check(t, "controls section", False, f"the skeleton of {path} has no controls (old module?)")
            continue
        try:
            arm = autorig_blender.build_rig(path, guides, module_dir=ARGS.module_dir)
        except Exception as e:  # a failed build is a failed check, the other templates still run
            check(t, "build", False, f"{type(e).__name__}: {e}")
            continue
        rig = Rig(arm, skeleton)
        print(f"{t}: {len(arm.data.bones)} bones ({len(rig.deform)} deform, {len(skeleton['controls'])} controls), "
              f"{len(skeleton.get('drivers') or [])} drivers, size {rig.size:.3g}")
        check_rest(t, rig)
        check_controls(t, rig)
        check_ik(t, rig)
        check_fk(t, rig)
        check_switch(t, rig)
        check_switch_match(t, rig)
        check_switch_operator(t, rig)
        check_drivers(t, rig)
        check_follow(t, rig)
        rig.reset()
        check_rest(t, rig)  # the checks leave the rig as they found it
        if t == "brachur" and not ARGS.example_dir:
            print("SKIP brachur skin: no --example-dir (make_example's folder)")
        elif t == "brachur":
            mesh_path = os.path.join(ARGS.example_dir, "brachur_mesh.obj")
            if not os.path.isfile(mesh_path):
                check(t, "skin", False, f"the example creature is missing (run make_example): {mesh_path}")
            else:
                check_skin(rig, mesh_path)

    # The panel's operator, from the scene settings.
    reset_scene()
    path, guides = sources(ARGS.templates[0])
    settings = bpy.context.scene.autorig
    settings.template, settings.guides, settings.bone_names = path, guides or "", 'AUTORIG'
    result = bpy.ops.object.autorig_build_rig()
    arm = bpy.context.view_layer.objects.active
    check(ARGS.templates[0], "operator", result == {'FINISHED'} and arm is not None and arm.type == 'ARMATURE',
          f"object.autorig_build_rig: {result}, active {arm.name if arm else None}")

    failed = [r for r in results if not r[2]]
    print(f"autorig build_rig test: {len(results) - len(failed)} of {len(results)} checks passed"
          + (": failed " + ", ".join(f"{t} {n}" for t, n, _, _ in failed) if failed else ""))
    sys.exit(1 if failed else 0)


main()
