# Concrete module types, one file each. Each registers itself with the framework's registry from a
# static initialiser, so consumers link this library whole (autorig::modules below): otherwise the
# linker would drop the object files nothing refers to by name.
file(GLOB MODULE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(autorig_modules_impl STATIC ${MODULE_SOURCES})
target_link_libraries(autorig_modules_impl PUBLIC autorig_framework PRIVATE autorig_warnings)
set_target_properties(autorig_modules_impl PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(autorig_modules INTERFACE)
target_link_libraries(autorig_modules INTERFACE "$<LINK_LIBRARY:WHOLE_ARCHIVE,autorig_modules_impl>")
add_library(autorig::modules ALIAS autorig_modules)
