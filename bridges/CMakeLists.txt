# The DCC bridges: the Python module (`import autorig`). They sit on top of framework/, modules/
# and skinning/; nothing below depends on them. The Blender add-on (blender/autorig_blender.py) is
# plain Python over that module and needs no build; tests/bridges/blender runs it in Blender.
add_subdirectory(python)
