# link: the operator protocol. Messages and their two codecs (JSON, MessagePack), tokens and
# roles, command deduplication, and the WebSocket transport (Boost.Beast, header-only; kept in
# websocket.cpp alone, behind a pimpl, so that no public header includes it).
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
add_library(tandem_link
  auth.cpp
  codec.cpp
  dedup.cpp
  message.cpp
  telemetry.cpp
  websocket.cpp
)
add_library(Tandem::link ALIAS tandem_link)
target_link_libraries(tandem_link PUBLIC tandem_core Threads::Threads PRIVATE Boost::headers)
target_compile_definitions(tandem_link PRIVATE BOOST_ASIO_NO_DEPRECATED BOOST_BEAST_USE_STD_STRING_VIEW)
