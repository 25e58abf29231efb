"""What the Blender test scripts share (test_blender_addon.py, test_build_rig.py): reading the
example creature's OBJ, making a mesh object in that vertex order, and the mesh's posed vertices."""

import bpy
import numpy


def read_obj(path):
    """Positions and faces (0-based, n-gons kept, negative indices resolved) of an OBJ file."""
    positions, faces = [], []
    with open(path, encoding="utf-8") as f:
        for raw in f:
            line = raw.split("#", 1)[0].split()
            if not line:
                continue
            if line[0] == "v":
                positions.append([float(x) for x in line[1:4]])
            elif line[0] == "f":
                index = [int(t.split("/")[0]) for t in line[1:]]
                faces.append([i - 1 if i > 0 else len(positions) + i for i in index])
    return positions, faces


def make_mesh_object(name, positions, faces):
    """A mesh object from positions and faces, in this vertex order (from_pydata keeps it)."""
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(p) for p in positions], [], [tuple(f) for f in faces])
    mesh.validate(verbose=False, clean_customdata=False)
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def evaluated_world_positions(mesh_object):
    """The mesh's vertices after its modifiers (the Armature modifier), in world space."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    depsgraph.update()
    evaluated = mesh_object.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    co = numpy.empty(len(mesh.vertices) * 3, dtype=numpy.float64)
    mesh.vertices.foreach_get("co", co)
    evaluated.to_mesh_clear()
    co = co.reshape(-1, 3)
    m = numpy.array(mesh_object.matrix_world, dtype=numpy.float64)
    return co @ m[:3, :3].T + m[:3, 3]
