file(GLOB CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
tandem_test(tandem-core-tests SOURCES ${CORE_TESTS} LIBS tandem_core LABELS core)
