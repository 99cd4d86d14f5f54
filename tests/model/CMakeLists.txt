file(GLOB MODEL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(MODEL_TESTS)
  tandem_test(tandem-model-tests SOURCES ${MODEL_TESTS} LIBS tandem_model LABELS model)
  # The example documents and docs/checks.md are test data.
  target_compile_definitions(tandem-model-tests PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # With the generic states built, the examples are also checked and built against the real ones.
  if(TARGET tandem_states)
    target_link_libraries(tandem-model-tests PRIVATE tandem_states)
    target_compile_definitions(tandem-model-tests PRIVATE TANDEM_HAVE_GENERIC_STATES=1)
  endif()
endif()
# The examples use the simulated site's states too: its plugin is loaded when it is built.
if(TARGET tandem-model-tests AND TARGET tandem_sim_states)
  add_dependencies(tandem-model-tests tandem_sim_states)
  target_compile_definitions(tandem-model-tests PRIVATE TANDEM_SIM_PLUGIN_DIR="${TANDEM_SIM_PLUGIN_DIR}")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/plugin.cmake)  # plugins: test plugins, probe, package test
