"""What the Python module's tests share: where things are (from the environment CTest sets), running
the built CLI, and a small OBJ reader of the test's own, so that a mesh reaches autorig as a DCC
would hand it over: plain positions and faces, not a file."""

import json
import os
import subprocess
import tempfile

SOURCE_DIR = os.environ.get("AUTORIG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..", ".."))
CLI = os.environ.get("AUTORIG_CLI", "")
SHARED_DIR = os.environ.get("AUTORIG_SHARED_DIR", os.path.join(SOURCE_DIR, "..", "shared"))
EXAMPLE_DIR = os.environ.get("AUTORIG_EXAMPLE_DIR", "")

CONFIGS = os.path.join(SOURCE_DIR, "configs")
TEST_DATA = os.path.join(SOURCE_DIR, "tests", "data")
BRACHUR = os.path.join(CONFIGS, "brachur.json")
BRACHUR_GUIDES = os.path.join(CONFIGS, "brachur.guides.json")
PIECES_OBJ = os.path.join(TEST_DATA, "meshes", "pieces.obj")


def example_obj():
    """The example creature's OBJ (make_example, run by the CTest fixture), or None."""
    path = os.path.join(EXAMPLE_DIR, "brachur_mesh.obj") if EXAMPLE_DIR else ""
    return path if path and os.path.isfile(path) else None


def shared_models(extension=".glb"):
    """The shared models of one kind; [] when the shared folder is absent (the caller skips). A
    folder that is there but holds none is an error, not a reason to skip."""
    folder = os.path.join(SHARED_DIR, "models")
    if not os.path.isdir(folder):
        return []
    found = sorted(os.path.join(folder, f) for f in os.listdir(folder)
                   if f.lower().endswith(extension))
    if not found:
        raise AssertionError(folder + " holds no " + extension + " model")
    return found


def run_cli(*args):
    if not CLI:
        raise RuntimeError("AUTORIG_CLI is not set (CTest sets it to the built autorig)")
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)


def cli_error(*args):
    """The message the CLI prints for a failing command, without its "autorig: error: " prefix."""
    run = run_cli(*args)
    if run.returncode == 0:
        raise AssertionError("the CLI succeeded: " + " ".join(map(str, args)))
    lines = [l for l in run.stderr.splitlines() if l.startswith("autorig: error: ")]
    if len(lines) != 1:
        raise AssertionError("expected one error line from the CLI, got:\n" + run.stderr)
    return lines[0][len("autorig: error: "):]


def cli_warnings(stderr):
    return [l[len("autorig: warning: "):] for l in stderr.splitlines() if l.startswith("autorig: warning: ")]


def cli_skin(rig_args, mesh=None, strategy=None, overrides=None, extra=()):
    """Runs the CLI into a temporary folder: `autorig rig TEMPLATE [--guides G] --mesh MESH` when
    `mesh` is given (rig_args: ["--rig", TEMPLATE, "--guides", G]), else `autorig skin IN.glb`.
    Returns (weights, report, skeleton, stderr), the files parsed (skeleton None for a re-skin)."""
    with tempfile.TemporaryDirectory() as tmp:
        weights, report = os.path.join(tmp, "w.json"), os.path.join(tmp, "r.json")
        args = ["skin", *rig_args]
        skeleton = None
        if mesh is not None:
            skeleton = os.path.join(tmp, "s.json")
            options = dict(zip(rig_args[::2], rig_args[1::2]))
            args = ["rig", options["--rig"], "--mesh", mesh, "--skeleton", skeleton]
            if "--guides" in options:
                args += ["--guides", options["--guides"]]
        args += ["-o", weights, "--report", report, *extra]
        if strategy:
            args += ["--strategy", strategy]
        if overrides:
            args += ["--overrides", overrides]
        run = run_cli(*args)
        if run.returncode != 0:
            raise AssertionError("autorig " + " ".join(map(str, args)) + " failed:\n" + run.stderr)
        out = [load_json(weights), load_json(report)]
        out.append(load_json(skeleton) if skeleton else None)
        out.append(run.stderr)
        return tuple(out)


def load_json(path):
    with open(path) as f:
        return json.load(f)


def write_json(path, value):
    with open(path, "w") as f:
        json.dump(value, f)


def write_text(path, text):
    with open(path, "w") as f:
        f.write(text)


def per_vertex(weights_json):
    """The weights JSON (per joint, vertex -> weight) turned around: per vertex, a sorted list of
    (joint index, weight)."""
    n = weights_json["vertex_count"]
    out = [[] for _ in range(n)]
    for entry in weights_json["joints"]:
        for v, w in zip(entry["vertices"], entry["weights"]):
            out[v].append((entry["index"], w))
    return [sorted(x) for x in out]


def read_obj(path):
    """positions (list of [x, y, z]), faces (list of lists, 0-based, n-gons kept), objects (one number
    per vertex, or None without "o" statements): the OBJ's own vertex order, as a DCC would hold it."""
    positions, faces, objects = [], [], []
    current, since_object, any_object = 0, False, False
    with open(path) as f:
        for raw in f:
            line = raw.split("#", 1)[0].split()
            if not line:
                continue
            if line[0] == "v":
                positions.append([float(x) for x in line[1:4]])
                objects.append(current)
                since_object = True
            elif line[0] in ("f", "fo"):
                face = []
                for token in line[1:]:
                    i = int(token.split("/")[0])
                    face.append(i - 1 if i > 0 else len(positions) + i)
                faces.append(face)
            elif line[0] == "o":
                if since_object:
                    current += 1
                since_object = False
                any_object = True
    return positions, faces, (objects if any_object else None)
