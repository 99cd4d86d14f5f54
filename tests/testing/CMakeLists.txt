# Behavior tests: unit tests of the test file format and the runner, every example's test files
# run through `tandem test` as a user runs them, and the command itself end to end.
file(GLOB TESTING_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(TESTING_TESTS)
  tandem_test(tandem-testing-tests SOURCES ${TESTING_TESTS} LIBS tandem_testing LABELS testing)
  # The example behaviors and their test files are test data.
  target_compile_definitions(tandem-testing-tests PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Example behaviors of the simulated site use its states' plugin.
  if(TARGET tandem_sim_states)
    target_compile_definitions(tandem-testing-tests PRIVATE TANDEM_EXAMPLE_PLUGINS="${TANDEM_SIM_PLUGIN_DIR}")
    add_dependencies(tandem-testing-tests tandem_sim_states)
  endif()
endif()
if(TARGET tandem)
  add_test(NAME behavior-tests
           COMMAND $<TARGET_FILE:tandem> test ${PROJECT_SOURCE_DIR}/examples
                   --junit ${CMAKE_CURRENT_BINARY_DIR}/behavior-tests.xml)
  add_test(NAME tandem-test-command
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/command_test.sh $<TARGET_FILE:tandem> ${PROJECT_SOURCE_DIR})
  set_tests_properties(behavior-tests tandem-test-command PROPERTIES LABELS testing TIMEOUT 120)
  # Example behaviors of the simulated site use its states: its plugin is on the search path when
  # it is built, as for a user who passes --plugin-path.
  if(TARGET tandem_sim_states)
    set_tests_properties(behavior-tests PROPERTIES ENVIRONMENT "TANDEM_PLUGIN_PATH=${TANDEM_SIM_PLUGIN_DIR}")
  endif()
endif()
