# ocs: the operator station. The mirror of the robot's behavior, the behavior library on disk, and
# the HTTP + WebSocket endpoint for browsers and `tandem op` (Boost.Beast, kept in server.cpp
# alone, behind a pimpl, so that no public header includes it).
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
add_library(tandem_ocs
  api.cpp
  http.cpp
  library.cpp
  mirror.cpp
  server.cpp
  station.cpp
  structure.cpp
)
add_library(Tandem::ocs ALIAS tandem_ocs)
target_link_libraries(tandem_ocs PUBLIC tandem_link tandem_model Threads::Threads PRIVATE tandem_codegen Boost::headers)
target_compile_definitions(tandem_ocs PRIVATE BOOST_ASIO_NO_DEPRECATED BOOST_BEAST_USE_STD_STRING_VIEW)
