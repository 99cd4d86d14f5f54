# tandem_add_plugin(NAME SOURCES... [LIBRARIES ...]): a state plugin, a shared library that the
# engine loads with dlopen (docs/plugins.md). It links Tandem::core, exports only its entry point
# (TANDEM_PLUGIN), and is called NAME.so: put its directory on TANDEM_PLUGIN_PATH to load it.
function(tandem_add_plugin name)
  cmake_parse_arguments(PLUGIN "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${name} MODULE ${PLUGIN_SOURCES} ${PLUGIN_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE Tandem::core ${PLUGIN_LIBRARIES})
  target_compile_features(${name} PRIVATE cxx_std_20)
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    POSITION_INDEPENDENT_CODE ON)
  if(NOT APPLE)
    # The plugin's copy of the static Tandem libraries stays its own: none of it is exported.
    target_link_options(${name} PRIVATE "LINKER:--exclude-libs,ALL")
  endif()
  # GCC's "unique" symbols would pin the library in memory for good: without them it is unloaded
  # once the last state implementation from it is gone, and a rebuilt plugin can be loaded again.
  target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-gnu-unique>)
endfunction()
