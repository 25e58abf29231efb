# The `autorig` command-line tool and the programs beside it. They sit on top of the framework, the
# modules and the skinning library; nothing below them depends on them. Each subcommand lives in its
# own file under cli/.
find_package(CLI11 2.1 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  # CLI11 is header-only; without a CMake package config the header is enough.
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 SYSTEM INTERFACE ${CLI11_INCLUDE_DIR})
endif()

file(GLOB AUTORIG_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(autorig autorig.cpp ${AUTORIG_CLI_SOURCES})
target_include_directories(autorig PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(autorig PRIVATE AUTORIG_VERSION="${PROJECT_VERSION}")
target_link_libraries(autorig PRIVATE autorig_skinning autorig_framework autorig::modules CLI11::CLI11 fmt::fmt
  autorig_warnings)

# The generated creature (rigid pieces along a rig's bones) that make_example and bench_skin share.
add_library(autorig_creature STATIC creature_mesh.cpp)
target_include_directories(autorig_creature PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(autorig_creature PUBLIC autorig_skinning autorig_framework autorig::modules
  PRIVATE fmt::fmt autorig_warnings)

# make_example: the bundled Brachur-like example mesh (OBJ) and its true skinning (GLB).
add_executable(make_example make_example.cpp)
target_compile_definitions(make_example PRIVATE AUTORIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(make_example PRIVATE autorig_creature CLI11::CLI11 fmt::fmt autorig_warnings)

# What the benchmark programs share: child processes timed, Blender's automatic weights script.
add_library(autorig_bench_child STATIC bench_child.cpp)
target_include_directories(autorig_bench_child PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(autorig_bench_child PUBLIC autorig_framework PRIVATE autorig_warnings)

# bench_skin: times the skinning stages and `autorig skin` at 10^4 .. 10^6 vertices (not a test).
add_executable(bench_skin bench_skin.cpp)
target_compile_definitions(bench_skin PRIVATE
  AUTORIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AUTORIG_BENCH_DIR="${PROJECT_BINARY_DIR}/bench"
  AUTORIG_CLI="$<TARGET_FILE:autorig>")
target_link_libraries(bench_skin PRIVATE autorig_creature autorig_bench_child CLI11::CLI11 fmt::fmt
  autorig_warnings)
add_dependencies(bench_skin autorig)

# bench_smooth: smooth weights against the artist's (the referee's vertex error) and Blender's
# automatic weights on the organic corpus, and `autorig skin`'s time on a model subdivided to 5*10^4
# and 10^6 vertices (not a test).
add_executable(bench_smooth bench_smooth.cpp)
target_compile_definitions(bench_smooth PRIVATE
  AUTORIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AUTORIG_BENCH_DIR="${PROJECT_BINARY_DIR}/bench_smooth"
  AUTORIG_CLI="$<TARGET_FILE:autorig>")
target_link_libraries(bench_smooth PRIVATE autorig_bench_child autorig_skinning autorig_framework
  CLI11::CLI11 fmt::fmt autorig_warnings)
add_dependencies(bench_smooth autorig)

# fit_bone_rank: fits the default strategy's parameters (skinning/bone_rank_parameters.inc) on
# the shared corpus and reports their leave-one-model-out figures; CI checks the shipped ones.
add_executable(fit_bone_rank fit_bone_rank.cpp fit_bone_rank_math.cpp)
target_include_directories(fit_bone_rank PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fit_bone_rank PRIVATE autorig_skinning autorig_framework fmt::fmt
  autorig_warnings)
