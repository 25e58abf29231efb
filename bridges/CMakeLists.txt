# The DCC bridges: the Python module (`import autorig`). They sit on top of framework/, modules/
# and skinning/; nothing below depends on them.
add_subdirectory(python)
