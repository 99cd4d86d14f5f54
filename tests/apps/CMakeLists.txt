# The tandem command end to end, as a user runs it.
if(TARGET tandem)
  add_test(NAME tandem-cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:tandem> ${PROJECT_SOURCE_DIR})
  set_tests_properties(tandem-cli PROPERTIES LABELS apps TIMEOUT 600)
endif()
