cmake_minimum_required(VERSION 3.24)
project(autorig VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AUTORIG_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(AUTORIG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AUTORIG_BUILD_TESTS "Build the GoogleTest suites" ON)
option(AUTORIG_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; see tests/fuzz/README.md)" OFF)

add_library(autorig_warnings INTERFACE)
target_compile_options(autorig_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual
  # GCC 12 reports false -Wrestrict errors inside libstdc++ string concatenation at -O2+ (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(AUTORIG_WERROR)
  target_compile_options(autorig_warnings INTERFACE -Werror)
endif()
if(AUTORIG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # With the sanitizers on, GCC 12 reports false -Wmaybe-uninitialized inside <regex> and <functional>.
  target_compile_options(autorig_warnings INTERFACE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
endif()

if(AUTORIG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AUTORIG_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(nlohmann_json 3.10 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)

add_subdirectory(framework)
add_subdirectory(modules)
add_subdirectory(skinning)
add_subdirectory(tools)

# The DCC bridges (bridges/). Not in AUTORIG_SANITIZE builds: an ASan-instrumented module cannot be
# loaded cleanly into python3 or Blender, which are not linked with the ASan runtime.
option(AUTORIG_BUILD_BRIDGES "Build the DCC bridges (the Python module and what runs through it)" ON)
if(AUTORIG_BUILD_BRIDGES AND NOT AUTORIG_SANITIZE AND NOT AUTORIG_FUZZ)
  add_subdirectory(bridges)
endif()

if(AUTORIG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# The fuzz harness; tests/CMakeLists.txt adds it where the suites are built.
if(AUTORIG_FUZZ AND NOT AUTORIG_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
