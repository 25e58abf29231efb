# Meshes, shells, rigid strategies, weights and their readers and writers. Knows skeletons and
# chains (framework) but no module type. glTF is read and written with nlohmann/json (from the
# framework) over the mapped file; see gltf_document.h for why not tinygltf. OBJ, OFF, STL and PLY
# are parsed here too, by readers of our own (mesh_io.cpp says why).
# FBX input (fbx_read.cpp); its headers are SYSTEM so that -Werror does not judge them.
find_package(assimp REQUIRED)
file(GLOB SKINNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(autorig_skinning STATIC ${SKINNING_SOURCES})
find_package(Threads REQUIRED)
target_link_libraries(autorig_skinning PUBLIC autorig_framework Threads::Threads PRIVATE autorig_warnings assimp::assimp)
set_target_properties(autorig_skinning PROPERTIES POSITION_INDEPENDENT_CODE ON)
