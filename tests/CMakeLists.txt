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
  gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

autorig_test_suite(framework autorig_framework autorig::modules)
autorig_test_suite(modules autorig_framework autorig::modules)
autorig_test_suite(skinning autorig_skinning autorig_framework autorig::modules)
autorig_test_suite(cli autorig_framework autorig::modules)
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
