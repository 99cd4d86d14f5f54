# engine: the onboard executive: tick thread, command inbox, worker for new versions, heartbeat.
find_package(Threads REQUIRED)
add_library(tandem_engine executive.cpp)
add_library(Tandem::engine ALIAS tandem_engine)
target_link_libraries(tandem_engine PUBLIC tandem_core Threads::Threads)
