# `import autorig` (pybind11). Built against Debian's own Python (/usr/bin/python3, 3.11), not the
# first python3 on PATH: Debian's Blender 3.4 embeds the system Python 3.11 and loads this same
# module. The module lands in build/bridges/python/ (autorig.cpython-311-<arch>.so); put that folder
# on PYTHONPATH (or sys.path) to import it.
set(AUTORIG_PYTHON /usr/bin/python3 CACHE FILEPATH
  "The Python the autorig module is built for and tested with (Debian's, which Blender uses)")
set(Python_EXECUTABLE ${AUTORIG_PYTHON})
find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation or stripping (the libraries below are not built for LTO).
pybind11_add_module(autorig_python MODULE NO_EXTRAS module.cpp convert.cpp)
set_target_properties(autorig_python PROPERTIES
  OUTPUT_NAME autorig
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bridges/python)
# Python's headers as system headers, so the project's warnings (old-style casts ...) stay ours.
target_include_directories(autorig_python SYSTEM PRIVATE ${Python_INCLUDE_DIRS})
target_compile_definitions(autorig_python PRIVATE AUTORIG_VERSION="${PROJECT_VERSION}")
target_link_libraries(autorig_python PRIVATE autorig_skinning autorig_framework autorig::modules
  autorig_warnings)

# Where the tests (tests/bridges/) find the module and the interpreter.
set(AUTORIG_PYTHON_MODULE_DIR ${PROJECT_BINARY_DIR}/bridges/python CACHE INTERNAL "")
set(AUTORIG_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "")
