"""What the Maya bridge's tests share: paths (from the environment CTest sets, or guessed from this
file's place in the source tree), a test mesh, and running the real autorig CLI for reference."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.environ.get("AUTORIG_SOURCE_DIR") or os.path.normpath(os.path.join(HERE, "..", "..", ".."))
CLI = os.environ.get("AUTORIG_CLI") or os.path.join(SOURCE_DIR, "build", "tools", "autorig")
OUTPUT_ROOT = os.environ.get("AUTORIG_TEST_OUTPUT")
TEMPLATE = os.path.join(SOURCE_DIR, "configs", "brachur.json")
GUIDES = os.path.join(SOURCE_DIR, "configs", "brachur.guides.json")

sys.path.insert(0, os.path.join(SOURCE_DIR, "bridges", "maya"))


def use_fake_maya():
    """Puts the fake `maya` package first on the path (never a real Maya's)."""
    fake = os.path.join(HERE, "fake_maya")
    if fake not in sys.path:
        sys.path.insert(0, fake)
    import maya  # noqa: F401
    if not os.path.abspath(maya.__file__).startswith(fake):
        raise RuntimeError("a real maya package shadows the fake one: %s" % maya.__file__)


def need_cli(test):
    if not (os.path.isfile(CLI) and os.access(CLI, os.X_OK)):
        raise unittest.SkipTest("autorig CLI not built at %s" % CLI)


def fresh_dir(test):
    """An empty folder for the running test (under AUTORIG_TEST_OUTPUT when CTest sets it)."""
    if OUTPUT_ROOT:
        path = os.path.join(OUTPUT_ROOT, test.id())
        shutil.rmtree(path, ignore_errors=True)
        os.makedirs(path)
        return path
    path = tempfile.mkdtemp(prefix="autorig_maya_test_")
    test.addCleanup(shutil.rmtree, path, True)
    return path


def boxes_mesh():
    """Two boxes of 8 shared corners (6 quads each) around Brachur's lower spine and left shin,
    the corners in a scrambled order: (points, face_counts, face_connects) as MFnMesh gives them."""
    boxes = [((-3.0, 113.0, -7.0), (3.0, 122.0, 1.0)), ((10.0, 15.0, -3.0), (16.0, 55.0, 3.0))]
    order = [5, 2, 7, 0, 3, 6, 1, 4]  # slot -> corner bits
    slot_of = {bits: slot for slot, bits in enumerate(order)}
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    points, counts, connects = [], [], []
    for b, (lo, hi) in enumerate(boxes):
        for bits in order:
            points.append(tuple(hi[a] if bits & (1 << a) else lo[a] for a in range(3)))
        for q in quads:
            counts.append(4)
            connects += [b * 8 + slot_of[c] for c in q]
    return points, counts, connects


def spine_tube_mesh():
    """An open tube of radius 8 round Brachur's spine (its joints spine_C_1 .. spine_C_5 are at
    y = 112 .. 160, z about -3.5), 13 rings of 8 vertices from y = 112 to 160 with quads between:
    a shell whose skin bends at the spine's joints, so that smooth weights blend it. (points,
    face_counts, face_connects) as MFnMesh gives them."""
    import math
    rings, segments = 13, 8
    points = [(8.0 * math.cos(2 * math.pi * s / segments), 112.0 + 4.0 * r,
               -3.5 + 8.0 * math.sin(2 * math.pi * s / segments))
              for r in range(rings) for s in range(segments)]
    counts, connects = [], []
    for r in range(rings - 1):
        for s in range(segments):
            counts.append(4)
            connects += [r * segments + s, r * segments + (s + 1) % segments,
                         (r + 1) * segments + (s + 1) % segments, (r + 1) * segments + s]
    return points, counts, connects


def run_cli(args, cwd):
    run = subprocess.run([CLI] + list(args), cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         universal_newlines=True)
    if run.returncode != 0:
        raise AssertionError("autorig %s failed (%d): %s" % (" ".join(args), run.returncode, run.stderr))
    return run


def write_reference_obj(path, points, counts, connects):
    """The mesh as OBJ, written here independently of the bridge's write_obj."""
    with open(path, "w") as f:
        for p in points:
            f.write("v %r %r %r\n" % p)
        at = 0
        for c in counts:
            f.write("f %s\n" % " ".join(str(v + 1) for v in connects[at:at + c]))
            at += c


def read_obj(path):
    """An OBJ's vertices and faces as MFnMesh gives a mesh: (points, face_counts, face_connects),
    0-based, in the file's vertex order (texture and normal indices dropped)."""
    points, counts, connects = [], [], []
    with open(path) as f:
        for line in f:
            fields = line.split()
            if not fields:
                continue
            if fields[0] == "v":
                points.append(tuple(float(c) for c in fields[1:4]))
            elif fields[0] == "f":
                face = [int(t.split("/")[0]) for t in fields[1:]]
                counts.append(len(face))
                connects += [i - 1 if i > 0 else len(points) + i for i in face]
    return points, counts, connects
