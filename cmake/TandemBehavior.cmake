# tandem_add_behavior(NAME SOURCES... [LIBRARIES ...]): a behavior plugin (docs/codegen.md), the
# sources `tandem codegen` generated compiled into a shared library that the engine loads from the
# behavior search path (TANDEM_BEHAVIOR_PATH). It is a plugin like a state plugin (tandem_add_plugin:
# Tandem::core only, nothing exported but the entry point, unloadable again) plus one source of its
# own that holds the entry point, TANDEM_BEHAVIOR_PLUGIN(). LIBRARIES are for the manual sections.
if(NOT COMMAND tandem_add_plugin)
  include(${CMAKE_CURRENT_LIST_DIR}/TandemPlugin.cmake)
endif()

function(tandem_add_behavior name)
  cmake_parse_arguments(BEHAVIOR "" "" "SOURCES;LIBRARIES" ${ARGN})
  set(sources ${BEHAVIOR_SOURCES} ${BEHAVIOR_UNPARSED_ARGUMENTS})
  if(NOT sources)
    message(FATAL_ERROR "tandem_add_behavior(${name}): give it the sources tandem codegen generated (SOURCES ...)")
  endif()
  set(entry ${CMAKE_CURRENT_BINARY_DIR}/${name}_behavior_entry.cpp)
  file(CONFIGURE OUTPUT ${entry} CONTENT
    "// The entry point of behavior plugin ${name}, written by tandem_add_behavior().\n#include <tandem/codegen/behavior_plugin.hpp>\nTANDEM_BEHAVIOR_PLUGIN();\n")
  tandem_add_plugin(${name} SOURCES ${sources} ${entry} LIBRARIES ${BEHAVIOR_LIBRARIES})
endfunction()
