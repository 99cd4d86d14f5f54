# core: state machines, autonomy, lock, pause, preempt, userdata. No I/O, no threads.
add_library(tandem_core
  behavior.cpp
  builder.cpp
  clock.cpp
  container.cpp
  context.cpp
  leaf.cpp
  names.cpp
  node.cpp
  parameters.cpp
  registry.cpp
  spec.cpp
  switch.cpp
  userdata.cpp
)
add_library(Tandem::core ALIAS tandem_core)
target_include_directories(tandem_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(tandem_core PUBLIC nlohmann_json::nlohmann_json)
