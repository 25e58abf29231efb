# Meshes, shells, rigid strategies, weights and their readers and writers. Knows skeletons and
# chains (framework) but no module type. glTF is read and written with nlohmann/json (from the
# framework) over the mapped file; see gltf_document.h for why not tinygltf. OBJ, OFF, STL and PLY
# are parsed here too, by readers of our own (mesh_io.cpp says why).
# FBX input (fbx_read.cpp); its headers are SYSTEM so that -Werror does not judge them.
find_package(assimp REQUIRED)
file(GLOB SKINNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(autorig_skinning STATIC ${SKINNING_SOURCES})
find_package(Threads REQUIRED)
# Smooth weights solve one sparse positive definite system per bending shell (smooth_weights.cpp):
# SuiteSparse's CHOLMOD (Debian libsuitesparse-dev) factorises a 10^6-vertex surface supernodally,
# several times faster than Eigen's own simplicial Cholesky. Debian ships no CMake package for it.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
target_include_directories(autorig_skinning SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(autorig_skinning PUBLIC autorig_framework Threads::Threads PRIVATE autorig_warnings assimp::assimp ${CHOLMOD_LIBRARY})
# Draco-compressed glTF input (KHR_draco_mesh_compression, gltf_draco.cpp): Debian libdraco-dev.
find_package(draco REQUIRED)
target_link_libraries(autorig_skinning PRIVATE draco::draco)
set_target_properties(autorig_skinning PROPERTIES POSITION_INDEPENDENT_CODE ON)
