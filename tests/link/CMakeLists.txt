file(GLOB LINK_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(LINK_TESTS)
  tandem_test(tandem-link-tests SOURCES ${LINK_TESTS} LIBS tandem_link LABELS link)
endif()
