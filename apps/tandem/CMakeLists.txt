find_package(CLI11 REQUIRED)
add_executable(tandem main.cpp check.cpp fmt.cpp library.cpp run.cpp states.cpp terminal.cpp)
target_link_libraries(tandem PRIVATE tandem_model tandem_states tandem_engine CLI11::CLI11)
