file(GLOB OCS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(OCS_TESTS)
  # support/http.cpp is the tests' HTTP client (Boost.Beast); link/support/fault_proxy.hpp is
  # built on Boost.Asio.
  tandem_test(tandem-ocs-tests SOURCES ${OCS_TESTS} support/http.cpp LIBS tandem_ocs tandem_onboard tandem_states
              LABELS ocs)
  find_package(Boost 1.74 REQUIRED)
  target_link_libraries(tandem-ocs-tests PRIVATE Boost::headers)
  # The same Beast configuration as src/ocs and src/link: one definition of every inline function.
  target_compile_definitions(tandem-ocs-tests PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      BOOST_ASIO_NO_DEPRECATED BOOST_BEAST_USE_STD_STRING_VIEW)
  # The process tests run `tandem onboard`, `tandem ocs` and `tandem op` as separate programs.
  if(TARGET tandem)
    add_dependencies(tandem-ocs-tests tandem)
    target_compile_definitions(tandem-ocs-tests PRIVATE TANDEM_EXECUTABLE="$<TARGET_FILE:tandem>")
  endif()
endif()
# Compiled behaviors in the station's library: tutorial 2's Patrol, built for the code generation tests.
if(TARGET tandem-ocs-tests AND TARGET tandem-codegen-patrol-v1)
  add_dependencies(tandem-ocs-tests tandem-codegen-patrol-v1)
  target_compile_definitions(tandem-ocs-tests PRIVATE TANDEM_PATROL_V1="$<TARGET_FILE:tandem-codegen-patrol-v1>")
else()
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/compiled_test.cpp PROPERTIES HEADER_FILE_ONLY ON)
endif()
# With the tandem command built: the onboard, the station and the operators as separate processes.
if(TARGET tandem)
  add_test(NAME ocs.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:tandem> ${PROJECT_SOURCE_DIR})
  set_tests_properties(ocs.cli PROPERTIES LABELS ocs TIMEOUT 600)
endif()
