# The core: knows nothing of meshes, modules or tools.
file(GLOB FRAMEWORK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(autorig_framework STATIC ${FRAMEWORK_SOURCES})
target_include_directories(autorig_framework PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(autorig_framework PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen fmt::fmt
  PRIVATE autorig_warnings)
set_target_properties(autorig_framework PROPERTIES POSITION_INDEPENDENT_CODE ON)
