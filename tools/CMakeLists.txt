# The `autorig` command-line tool. It sits on top of the framework and the modules; nothing below
# it depends on it. Each subcommand lives in its own file under cli/.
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
target_link_libraries(autorig PRIVATE autorig_framework autorig::modules CLI11::CLI11 fmt::fmt autorig_warnings)
