# testing: behavior tests (docs/behavior-tests.md): test files, substitutes, scripted operators,
# the runner on simulated time, JUnit reports. Test files are read with libfyaml, as documents are;
# compiled behaviors are built with codegen, as the onboard builds them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
add_library(tandem_testing parse.cpp runner.cpp substitute.cpp yaml_tree.cpp)
add_library(Tandem::testing ALIAS tandem_testing)
target_link_libraries(tandem_testing PUBLIC tandem_model tandem_states PRIVATE tandem_codegen PkgConfig::FYAML)
# The model's YAML scalar rules (src/model/scalar.hpp), so that a value reads the same in a test file
# as in a behavior document.
target_include_directories(tandem_testing PRIVATE ${PROJECT_SOURCE_DIR}/src/model)
