file(GLOB STATES_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(STATES_TESTS)
  tandem_test(tandem-states-tests SOURCES ${STATES_TESTS} LIBS tandem_states LABELS states)
endif()
