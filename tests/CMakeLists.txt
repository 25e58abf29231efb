# One GoogleTest executable per area; every test_*.cpp in an area's folder belongs to it, so a new
# module's test is one new file in tests/modules/.
include(GoogleTest)

set(AUTORIG_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(AUTORIG_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared)

function(autorig_test_suite area)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(NOT sources)
    message(STATUS "tests/${area}: no tests yet")
    return()
  endif()
  add_executable(test_${area} ${sources})
  target_link_libraries(test_${area} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main autorig_warnings)
  target_compile_definitions(test_${area} PRIVATE
    AUTORIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AUTORIG_TEST_DATA="${AUTORIG_TEST_DATA}"
    AUTORIG_SHARED_DIR="${AUTORIG_SHARED_DIR}"
    AUTORIG_BINARY_DIR="${PROJECT_BINARY_DIR}"
    AUTORIG_CLI="$<TARGET_FILE:autorig>")
  set(environment "")
  if(AUTORIG_SANITIZE)
    # Leaks inside third-party libraries (Assimp's failed imports) are suppressed; see the file.
    set(environment ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tools/lsan.supp:print_suppressions=0")
  endif()
  # TIMEOUT: the slowest test (EvalSharedModels, every shared model re-skinned and scored) takes about
  # 170 s under the sanitizers on a loaded 2-core machine; a hung test still ends.
  gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ${environment})
endfunction()

autorig_test_suite(framework autorig_framework autorig::modules)
autorig_test_suite(modules autorig_framework autorig::modules)
autorig_test_suite(skinning autorig_skinning autorig_framework autorig::modules)
autorig_test_suite(cli autorig_skinning autorig_framework autorig::modules)
# The tests of the Maya deformerWeights writer read its XML with expat (libexpat1-dev); the Draco
# tests encode their fixtures with the Draco library (libdraco-dev; draco_test_files.h).
find_package(EXPAT REQUIRED)
find_package(draco REQUIRED)
foreach(suite test_skinning test_cli)
  if(TARGET ${suite})
    target_link_libraries(${suite} PRIVATE EXPAT::EXPAT draco::draco)
  endif()
endforeach()
# The Khronos glTF Validator, for the tests that check what autorig writes: Node.js (not found:
# they skip, saying so) and tools/validator/validate.mjs, whose npm package tools/setup.sh installs.
find_program(AUTORIG_NODE NAMES node nodejs DOC "Node.js, to run the Khronos glTF Validator")
set(AUTORIG_VALIDATOR_DEFINES
  AUTORIG_NODE="${AUTORIG_NODE}"
  AUTORIG_VALIDATOR="${PROJECT_SOURCE_DIR}/tools/validator/validate.mjs")
if(TARGET test_skinning)
  set_source_files_properties(skinning/test_gltf_write.cpp PROPERTIES
    COMPILE_DEFINITIONS "${AUTORIG_VALIDATOR_DEFINES}")
endif()
if(TARGET test_cli)
  add_dependencies(test_cli autorig make_example)
  target_compile_definitions(test_cli PRIVATE ${AUTORIG_VALIDATOR_DEFINES})
  # Its tests are the files tests/data/validator/inputs.txt lists, found when the tests are
  # discovered after linking: an edited list relinks, so the new inputs become tests.
  set_property(TARGET test_cli APPEND PROPERTY LINK_DEPENDS ${AUTORIG_TEST_DATA}/validator/inputs.txt)
endif()

# Every rig template in configs/ against configs/rig.schema.json, with Debian's python3-jsonschema
# (Debian's own python3, where apt puts it); and once against a template that breaks the schema,
# which the check must reject. Without python3-jsonschema both skip, saying so.
if(EXISTS /usr/bin/python3)
  set(AUTORIG_SCHEMA_TEST_PYTHON /usr/bin/python3)
else()
  find_package(Python3 COMPONENTS Interpreter)
  set(AUTORIG_SCHEMA_TEST_PYTHON ${Python3_EXECUTABLE})
endif()
if(AUTORIG_SCHEMA_TEST_PYTHON)
  set(schema_check ${AUTORIG_SCHEMA_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/configs/check_rig_schema.py
    ${PROJECT_SOURCE_DIR}/configs/rig.schema.json)
  add_test(NAME configs.EveryTemplateMatchesTheRigSchema
           COMMAND ${schema_check} ${PROJECT_SOURCE_DIR}/configs)
  add_test(NAME configs.ATemplateThatBreaksTheSchemaIsRejected
           COMMAND ${schema_check} ${AUTORIG_TEST_DATA}/bad/length_wrong_type.json)
  set_tests_properties(configs.EveryTemplateMatchesTheRigSchema
    configs.ATemplateThatBreaksTheSchemaIsRejected PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
  # Passes on the checker's own line for the broken option, whatever its exit code.
  set_tests_properties(configs.ATemplateThatBreaksTheSchemaIsRejected PROPERTIES
    PASS_REGULAR_EXPRESSION "length_wrong_type.json: does not match rig.schema.json at /modules/1/length")
else()
  message(STATUS "configs: no Python 3 interpreter, the templates are not checked against the schema")
endif()

# The bridges' tests: the Python module (tests/bridges/python) and the Blender add-on
# (tests/bridges/blender), both through the module built in bridges/python.
if(TARGET autorig_python)
  add_subdirectory(bridges/python)
  add_subdirectory(bridges/blender)
endif()

# ---- Maya bridge (bridges/maya) ----------------------------------------------------------------
# Python unittest suites that need no Maya: the deformerWeights XML read with xml.etree, the
# bridge's pure-Python parts, rig_selected() end to end through the CLI against a fake `maya`
# package (tests/bridges/maya/fake_maya), and the same through the real `autorig` module
# (test_module, skipped unless the module is built). Real Maya is never run.
# With the module built: the Python it is built for, told where the module is. Else the system's
# /usr/bin/python3 (the one a CI machine has), else any Python 3 CMake finds.
set(maya_test_environment
  "AUTORIG_CLI=$<TARGET_FILE:autorig>"
  "AUTORIG_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "AUTORIG_TEST_OUTPUT=${PROJECT_BINARY_DIR}/test_output/maya_bridge"
  "PYTHONDONTWRITEBYTECODE=1")
if(TARGET autorig_python AND AUTORIG_PYTHON_EXECUTABLE)
  set(AUTORIG_MAYA_TEST_PYTHON ${AUTORIG_PYTHON_EXECUTABLE})
  list(APPEND maya_test_environment
    "AUTORIG_PYTHON_MODULE_DIR=${AUTORIG_PYTHON_MODULE_DIR}"
    "AUTORIG_EXAMPLE_DIR=${AUTORIG_BRIDGES_EXAMPLE_DIR}")
elseif(EXISTS /usr/bin/python3)
  set(AUTORIG_MAYA_TEST_PYTHON /usr/bin/python3)
else()
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    set(AUTORIG_MAYA_TEST_PYTHON ${Python3_EXECUTABLE})
  endif()
endif()
if(AUTORIG_MAYA_TEST_PYTHON)
  foreach(suite pure deformer_weights_xml end_to_end module controls)
    add_test(NAME maya_bridge.${suite}
             COMMAND ${AUTORIG_MAYA_TEST_PYTHON} -m unittest -v test_${suite}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/bridges/maya)
    set_tests_properties(maya_bridge.${suite} PROPERTIES TIMEOUT 300
      ENVIRONMENT "${maya_test_environment}")
  endforeach()
  if(TARGET autorig_python)
    # The example creature (its OBJ) comes from the fixture tests/bridges/python defines.
    set_tests_properties(maya_bridge.module PROPERTIES FIXTURES_REQUIRED autorig_example_creature)
  endif()
else()
  message(STATUS "tests/bridges/maya: no Python 3 interpreter, the Maya bridge tests are not run")
endif()
add_subdirectory(house)

# The default strategy's shipped parameters are the ones tools/fit_bone_rank makes from the shared
# corpus (it exits 77, a skip, where ../shared is absent).
add_test(NAME skinning.BoneRankParametersAreTheFitOfTheCorpus
  COMMAND fit_bone_rank --quiet --skip-if-missing
          --check ${PROJECT_SOURCE_DIR}/skinning/bone_rank_parameters.inc
          ${AUTORIG_SHARED_DIR}/models ${AUTORIG_SHARED_DIR}/models/corpus/rigid)
set_tests_properties(skinning.BoneRankParametersAreTheFitOfTheCorpus PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 1500)

# The fuzz harness: fuzz_replay runs every reader over its seed corpus and regressions (fuzz/).
add_subdirectory(fuzz)
