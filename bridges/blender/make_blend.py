"""Writes a .blend of a rigged creature: autorig's control rig (autorig_blender.build_rig) from a template
(+ guides), and a mesh imported from an OBJ file and skinned to the rig's deform bones. Run headless:

    blender -b --factory-startup --python-exit-code 1 --python bridges/blender/make_blend.py -- \
        --module-dir build/bridges/python --template configs/brachur.json \
        --guides configs/brachur.guides.json --mesh out/brachur_mesh.obj -o out/brachur.blend

The file is written under a temporary name beside the output and renamed at the end, so a failed
run leaves no half-written .blend. Exits 1 on an error, with one line saying what went wrong."""

import argparse
import os
import sys

import bpy

sys.dont_write_bytecode = True  # no __pycache__ beside the add-on in the source tree
HERE = os.path.dirname(os.path.abspath(__file__))


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="make_blend.py")
    parser.add_argument("--module-dir", default="", help="folder of the autorig module (build/bridges/python)")
    parser.add_argument("--template", required=True, help="rig template, e.g. configs/brachur.json")
    parser.add_argument("--guides", default="", help="guides file, e.g. configs/brachur.guides.json")
    parser.add_argument("--mesh", required=True, help="the mesh, an OBJ file (Y-up, as make_example writes it)")
    parser.add_argument("-o", "--output", required=True, help="the .blend to write")
    return parser.parse_args(argv)


def enable_addon(module_dir):
    """The add-on beside this script, enabled as a user would, with its module folder preference set."""
    sys.path.insert(0, HERE)
    import addon_utils

    addon_utils.enable("autorig_blender", default_set=True, handle_error=None)
    import autorig_blender

    if module_dir:
        bpy.context.preferences.addons["autorig_blender"].preferences.module_dir = os.path.abspath(module_dir)
    autorig_blender.import_autorig(os.path.abspath(module_dir) if module_dir else None)
    return autorig_blender


def import_obj(path):
    """The one mesh object Blender's OBJ importer makes of `path` (the importer turns the object from
    Y-up to Blender's Z-up; its vertices stay as in the file)."""
    if not os.path.isfile(path):
        raise FileNotFoundError(f"no mesh file {path}")
    before = set(bpy.data.objects)
    bpy.ops.wm.obj_import(filepath=path)
    made = [o for o in bpy.data.objects if o not in before and o.type == 'MESH']
    if len(made) != 1:
        raise RuntimeError(f"the OBJ importer made {len(made)} mesh objects of {path}, expected 1")
    return made[0]


def save_blend(path):
    """Saves the scene as `path` by way of a temporary file in the same folder, then a rename."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    partial = os.path.join(folder, f".{os.path.basename(path)}.{os.getpid()}.partial.blend")
    try:
        bpy.ops.wm.save_as_mainfile(filepath=partial, check_existing=False, compress=True)
        os.replace(partial, path)
    finally:
        if os.path.exists(partial):
            os.remove(partial)


def main():
    args = parse_args()
    bpy.ops.wm.read_factory_settings(use_empty=True)  # no default cube, camera or light
    autorig_blender = enable_addon(args.module_dir)

    template = os.path.abspath(args.template)
    guides = os.path.abspath(args.guides) if args.guides else None
    arm = autorig_blender.build_rig(template, guides, module_dir=args.module_dir or None)

    mesh = import_obj(os.path.abspath(args.mesh))
    # Weights from the rig's rest-pose bones: the control bones are not deform bones, so every
    # vertex group is a deform bone's.
    _, result = autorig_blender.skin_mesh_object(mesh, armature_object=arm, module_dir=args.module_dir or None)
    # Parented (keeping its place) so that moving the rig object moves the mesh with it.
    world = mesh.matrix_world.copy()
    mesh.parent = arm
    mesh.matrix_parent_inverse = arm.matrix_world.inverted()
    mesh.matrix_world = world

    # Opened, the file shows the rig selected, ready for pose mode.
    for o in bpy.context.view_layer.objects:
        o.select_set(o == arm)
    bpy.context.view_layer.objects.active = arm
    save_blend(args.output)
    groups = len(mesh.vertex_groups)
    print(f"make_blend: wrote {args.output}: rig '{arm.name}' ({len(arm.data.bones)} bones), mesh '{mesh.name}' "
          f"({len(mesh.data.vertices)} vertices, {len(result.shells)} shells, {groups} vertex groups)")


try:
    main()
except Exception as e:  # one line for the set-up's log, and a failed exit
    print(f"make_blend: error: {type(e).__name__}: {e}", file=sys.stderr)
    sys.exit(1)
