# The Python module's tests (unittest), run by the Python the module is built for (Debian's
# /usr/bin/python3) with PYTHONPATH at the module's folder. They run the built CLI (AUTORIG_CLI) on
# the same meshes and compare its files with the module's dicts, weight for weight.
set(AUTORIG_BRIDGES_EXAMPLE_DIR ${PROJECT_BINARY_DIR}/tests/bridges/example CACHE INTERNAL "")
if(NOT TEST bridges_example_creature)
  # The example creature (make_example): an OBJ of 236 rigid pieces, for the Python and Blender tests.
  add_test(NAME bridges_example_creature COMMAND make_example -o ${AUTORIG_BRIDGES_EXAMPLE_DIR})
  set_tests_properties(bridges_example_creature PROPERTIES FIXTURES_SETUP autorig_example_creature)
endif()

foreach(name module cli_parity)
  add_test(NAME python.${name}
    COMMAND ${AUTORIG_PYTHON_EXECUTABLE} -B -m unittest -v test_${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.${name} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${AUTORIG_PYTHON_MODULE_DIR};AUTORIG_CLI=$<TARGET_FILE:autorig>;AUTORIG_SOURCE_DIR=${PROJECT_SOURCE_DIR};AUTORIG_SHARED_DIR=${AUTORIG_SHARED_DIR};AUTORIG_EXAMPLE_DIR=${AUTORIG_BRIDGES_EXAMPLE_DIR}"
    FIXTURES_REQUIRED autorig_example_creature
    TIMEOUT 900)
endforeach()
