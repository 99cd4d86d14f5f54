find_package(CLI11 REQUIRED)
add_executable(tandem main.cpp check.cpp codegen.cpp fmt.cpp library.cpp ocs.cpp onboard.cpp op.cpp run.cpp states.cpp terminal.cpp test.cpp)
target_link_libraries(tandem PRIVATE tandem_codegen tandem_ocs tandem_onboard tandem_states tandem_testing CLI11::CLI11)
