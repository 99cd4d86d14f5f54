# sim: the simulated rescue site of the paper's scenario (docs/sim.md). The world model is a library
# (tandem_sim); the robot's capability states are a plugin like any user's (tandem_sim_states.so),
# loaded with dlopen from build/plugins/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
add_library(tandem_sim operator_script.cpp site.cpp world.cpp yaml.cpp)
add_library(Tandem::sim ALIAS tandem_sim)
target_link_libraries(tandem_sim PUBLIC tandem_core PRIVATE PkgConfig::FYAML)

include(${PROJECT_SOURCE_DIR}/cmake/TandemPlugin.cmake)
set(TANDEM_SIM_PLUGIN_DIR ${PROJECT_BINARY_DIR}/plugins CACHE INTERNAL "where the sim plugin is built")
tandem_add_plugin(tandem_sim_states SOURCES states.cpp LIBRARIES tandem_sim)
set_target_properties(tandem_sim_states PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TANDEM_SIM_PLUGIN_DIR})
