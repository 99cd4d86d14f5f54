file(GLOB ONBOARD_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(ONBOARD_TESTS)
  tandem_test(tandem-onboard-tests SOURCES ${ONBOARD_TESTS} LIBS tandem_onboard tandem_states LABELS onboard)
  # The example documents are test data.
  target_compile_definitions(tandem-onboard-tests PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # link/support/fault_proxy.hpp is built on Boost.Asio (header-only).
  find_package(Boost 1.74 REQUIRED)
  target_link_libraries(tandem-onboard-tests PRIVATE Boost::headers)
endif()
# With the tandem command built: the onboard and the operator as separate processes.
if(TARGET tandem)
  add_test(NAME onboard.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:tandem>
                                    ${PROJECT_SOURCE_DIR})
  set_tests_properties(onboard.cli PROPERTIES LABELS onboard TIMEOUT 600)
endif()
# Compiled behaviors on the robot: tutorial 2's Patrol and its B', built for the code generation tests.
if(TARGET tandem-onboard-tests AND TARGET tandem-codegen-patrol-v1 AND TARGET tandem-codegen-patrol-v2)
  add_dependencies(tandem-onboard-tests tandem-codegen-patrol-v1 tandem-codegen-patrol-v2)
  target_compile_definitions(tandem-onboard-tests PRIVATE
    TANDEM_PATROL_V1="$<TARGET_FILE:tandem-codegen-patrol-v1>"
    TANDEM_PATROL_V2="$<TARGET_FILE:tandem-codegen-patrol-v2>")
else()
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/compiled_test.cpp PROPERTIES HEADER_FILE_ONLY ON)
endif()
