# The tandem command end to end, as a user runs it. The examples use the simulated site's states:
# its plugin is on the search path when it is built.
if(TARGET tandem)
  add_test(NAME tandem-cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:tandem> ${PROJECT_SOURCE_DIR})
  set_tests_properties(tandem-cli PROPERTIES LABELS apps TIMEOUT 600)
  if(TARGET tandem_sim_states)
    set_tests_properties(tandem-cli PROPERTIES ENVIRONMENT "TANDEM_PLUGIN_PATH=${TANDEM_SIM_PLUGIN_DIR}")
  endif()
endif()
