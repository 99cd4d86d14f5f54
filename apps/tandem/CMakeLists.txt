find_package(CLI11 REQUIRED)
add_executable(tandem main.cpp check.cpp codegen.cpp demo.cpp fmt.cpp library.cpp ocs.cpp onboard.cpp op.cpp run.cpp
                      states.cpp terminal.cpp test.cpp)
target_link_libraries(tandem PRIVATE tandem_codegen tandem_ocs tandem_onboard tandem_states tandem_sim tandem_testing
                                     CLI11::CLI11)
# `tandem demo` loads the sim plugin from build/plugins/.
if(TARGET tandem_sim_states)
  add_dependencies(tandem tandem_sim_states)
endif()
