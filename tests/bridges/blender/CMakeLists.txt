# The Blender add-on (bridges/blender), run headless in Debian's Blender 3.4:
#   blender -b --factory-startup --python-exit-code 1 --python test_blender_addon.py -- ARGS
# The script exits 1 when a check fails. Where blender is not installed each test only says so and
# counts as skipped. The tests share the example creature with the Python tests (make_example).
find_program(AUTORIG_BLENDER blender)
foreach(case template armature smooth gltf obj_import rerun overrides mirror gltf_numpy)
  if(AUTORIG_BLENDER)
    add_test(NAME blender.${case}
      COMMAND ${AUTORIG_BLENDER} -b --factory-startup --python-exit-code 1
              --python ${CMAKE_CURRENT_SOURCE_DIR}/test_blender_addon.py --
              --addon-dir ${PROJECT_SOURCE_DIR}/bridges/blender
              --module-dir ${AUTORIG_PYTHON_MODULE_DIR}
              --source-dir ${PROJECT_SOURCE_DIR}
              --example-dir ${AUTORIG_BRIDGES_EXAMPLE_DIR}
              --shared-dir ${AUTORIG_SHARED_DIR}
              --out-dir ${CMAKE_CURRENT_BINARY_DIR}/${case}
              --case ${case})
    set_tests_properties(blender.${case} PROPERTIES
      FIXTURES_REQUIRED autorig_example_creature
      TIMEOUT 900)
  else()
    add_test(NAME blender.${case}
      COMMAND ${CMAKE_COMMAND} -E echo "blender is not installed: the Blender add-on test '${case}' is skipped")
    set_tests_properties(blender.${case} PROPERTIES SKIP_REGULAR_EXPRESSION "is skipped")
  endif()
endforeach()

# The control rig (autorig_blender.build_rig): biped, brachur and quadruped built from configs/ through
# the autorig module; rest pose kept, IK reach and pole plane, FK branches, IK/FK switch without a jump;
# the example creature skinned to the Brachur's deform bones moves with the controls, its shells rigid;
# switch_ik_fk matches the side it switches to onto the current pose (FK -> IK -> FK -> IK, no jump).
if(AUTORIG_BLENDER)
  add_test(NAME blender.build_rig
    COMMAND ${AUTORIG_BLENDER} -b --factory-startup --python-exit-code 1
            --python ${CMAKE_CURRENT_SOURCE_DIR}/test_build_rig.py --
            --addon-dir ${PROJECT_SOURCE_DIR}/bridges/blender
            --module-dir ${AUTORIG_PYTHON_MODULE_DIR}
            --source-dir ${PROJECT_SOURCE_DIR}
            --example-dir ${AUTORIG_BRIDGES_EXAMPLE_DIR}
            --templates biped brachur quadruped)
  set_tests_properties(blender.build_rig PROPERTIES
    FIXTURES_REQUIRED autorig_example_creature
    TIMEOUT 600)
else()
  add_test(NAME blender.build_rig
    COMMAND ${CMAKE_COMMAND} -E echo "blender is not installed: the Blender control rig test is skipped")
  set_tests_properties(blender.build_rig PROPERTIES SKIP_REGULAR_EXPRESSION "is skipped")
endif()
