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
  # The tutorial's compiled Patrol (examples/t02_compiled_behavior), for `run: compiled:`.
  if(TARGET patrol)
    target_compile_definitions(tandem-testing-tests PRIVATE TANDEM_EXAMPLE_BEHAVIORS="$<TARGET_FILE:patrol>")
    add_dependencies(tandem-testing-tests patrol)
  endif()
  # Every document of examples/behaviors compiled into one plugin (tests/codegen), to run their
  # test files compiled.
  if(TARGET tandem-codegen-examples)
    target_compile_definitions(tandem-testing-tests PRIVATE
                               TANDEM_COMPILED_EXAMPLES="$<TARGET_FILE:tandem-codegen-examples>")
    add_dependencies(tandem-testing-tests tandem-codegen-examples)
  endif()
endif()
if(TARGET tandem)
  # The examples' compiled behaviors are on the behavior path, as for a user who passes --behavior-path.
  set(example_behaviors)
  set(patrol_plugin)
  if(TARGET patrol)
    set(example_behaviors --behavior-path $<TARGET_FILE:patrol>)
    set(patrol_plugin $<TARGET_FILE:patrol>)
  endif()
  add_test(NAME behavior-tests
           COMMAND $<TARGET_FILE:tandem> test ${PROJECT_SOURCE_DIR}/examples
                   --junit ${CMAKE_CURRENT_BINARY_DIR}/behavior-tests.xml ${example_behaviors})
  add_test(NAME tandem-test-command
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/command_test.sh $<TARGET_FILE:tandem> ${PROJECT_SOURCE_DIR}
                   ${patrol_plugin})
  set_tests_properties(behavior-tests tandem-test-command PROPERTIES LABELS testing TIMEOUT 120)
  # Example behaviors of the simulated site use its states: its plugin is on the search path when
  # it is built, as for a user who passes --plugin-path.
  if(TARGET tandem_sim_states)
    set_tests_properties(behavior-tests PROPERTIES ENVIRONMENT "TANDEM_PLUGIN_PATH=${TANDEM_SIM_PLUGIN_DIR}")
  endif()
endif()
