# The fuzz harness (README.md): one reader per kind of input file, run either by libFuzzer (clang,
# AUTORIG_FUZZ=ON: one fuzz_READER binary each) or, in every other build, by fuzz_replay over the
# seed corpus (corpus/READER) and the regressions (tests/data/fuzz/READER), one ctest test each.
set(AUTORIG_FUZZ_READERS template guides overrides obj ply off stl gltf glb fbx)

add_library(autorig_fuzz_readers STATIC fuzz_readers.cpp)
target_link_libraries(autorig_fuzz_readers PUBLIC autorig_skinning autorig_framework autorig::modules
  PRIVATE autorig_warnings)
target_compile_definitions(autorig_fuzz_readers PRIVATE
  AUTORIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AUTORIG_FUZZ_WORK_DIR="${PROJECT_BINARY_DIR}/fuzz_work")

if(AUTORIG_FUZZ)
  foreach(reader ${AUTORIG_FUZZ_READERS})
    add_executable(fuzz_${reader} fuzz_target.cpp)
    target_compile_definitions(fuzz_${reader} PRIVATE AUTORIG_FUZZ_READER="${reader}")
    target_link_libraries(fuzz_${reader} PRIVATE autorig_fuzz_readers autorig_warnings)
    target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  endforeach()
  return()
endif()

add_executable(fuzz_replay replay_main.cpp)
target_link_libraries(fuzz_replay PRIVATE autorig_fuzz_readers autorig_warnings)
set(environment "")
if(AUTORIG_SANITIZE)
  set(environment ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tools/lsan.supp:print_suppressions=0")
endif()
# Writes the generated seeds (corpus/README.md); run by hand, not a test.
add_executable(fuzz_make_seeds make_seeds.cpp)
target_compile_definitions(fuzz_make_seeds PRIVATE AUTORIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AUTORIG_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(fuzz_make_seeds PRIVATE autorig_skinning autorig_framework autorig::modules
  nlohmann_json::nlohmann_json autorig_warnings)
foreach(reader ${AUTORIG_FUZZ_READERS})
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${reader})
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/data/fuzz/${reader})
    list(APPEND inputs ${PROJECT_SOURCE_DIR}/tests/data/fuzz/${reader})
  endif()
  add_test(NAME fuzz.replay.${reader} COMMAND fuzz_replay ${reader} --seconds 20 ${inputs})
  set_tests_properties(fuzz.replay.${reader} PROPERTIES TIMEOUT 300 ${environment})
endforeach()
