file(GLOB ENGINE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(ENGINE_TESTS)
  tandem_test(tandem-engine-tests SOURCES ${ENGINE_TESTS} LIBS tandem_engine LABELS engine)
endif()
