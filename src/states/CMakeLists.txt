# states: the generic states FlexBE ships (log, wait, calculation, decision, input, ...).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4)
file(GLOB_RECURSE STATES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT STATES_SOURCES)
  return()  # nothing built yet
endif()
add_library(tandem_states ${STATES_SOURCES})
add_library(Tandem::states ALIAS tandem_states)
target_link_libraries(tandem_states PUBLIC tandem_core PRIVATE PkgConfig::LUA)
