# model: behavior documents (parse, check, build, write), the state library's plugins and metadata.
# Documents are read with libfyaml's event parser: measured 8x faster than yaml-cpp on a 1000-state
# document (docs/benchmarks-model.md), with line and column on every event.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
file(GLOB_RECURSE MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT MODEL_SOURCES)
  return()  # nothing built yet
endif()
add_library(tandem_model ${MODEL_SOURCES})
add_library(Tandem::model ALIAS tandem_model)
target_link_libraries(tandem_model PUBLIC tandem_core PRIVATE PkgConfig::FYAML ${CMAKE_DL_LIBS})
