file(GLOB LINK_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(LINK_TESTS)
  tandem_test(tandem-link-tests SOURCES ${LINK_TESTS} LIBS tandem_link LABELS link)
  # support/fault_proxy.hpp is built on Boost.Asio (header-only).
  find_package(Boost 1.74 REQUIRED)
  target_link_libraries(tandem-link-tests PRIVATE Boost::headers)
endif()
