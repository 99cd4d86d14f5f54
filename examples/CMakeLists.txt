# Numbered tutorials; docs/ follows them one to one.
add_executable(t01_first_behavior t01_first_behavior.cpp)
target_link_libraries(t01_first_behavior PRIVATE tandem_core)
add_subdirectory(t02_compiled_behavior)
