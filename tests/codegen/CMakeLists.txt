# Code generation tests (tests/codegen/*_test.cpp), with the behavior plugins they load, all built
# with the tests (no compiler runs while they run):
# - examples.so: every document of examples/behaviors (and data/values.yaml), generated when the tests are built (by
#   tandem-codegen-generate, the library call behind `tandem codegen`) into one plugin;
# - patrol_v1.so and patrol_v2.so: the tutorial's Patrol (examples/t02_compiled_behavior) as B, and
#   B' regenerated from it with a new model (data/patrol_v2), for runtime switches;
# - broken ones: a model edited in the source, another ABI version, a state plugin.
if(NOT TARGET tandem_codegen OR NOT TARGET tandem_states OR NOT COMMAND tandem_add_behavior)
  return()
endif()

add_executable(tandem-codegen-generate ${CMAKE_CURRENT_SOURCE_DIR}/generate_tool.cpp)
target_link_libraries(tandem-codegen-generate PRIVATE tandem_codegen)

set(TANDEM_CODEGEN_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
function(tandem_codegen_test_plugin target output)
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${output} LIBRARY_OUTPUT_DIRECTORY ${TANDEM_CODEGEN_PLUGIN_DIR})
  set(TANDEM_CODEGEN_TEST_PLUGINS ${TANDEM_CODEGEN_TEST_PLUGINS} ${target} PARENT_SCOPE)
endfunction()

# data/values.yaml joins them: values whose literals are easy to get wrong.
file(GLOB example_documents CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/behaviors/*.yaml)
list(APPEND example_documents ${CMAKE_CURRENT_SOURCE_DIR}/data/values.yaml)
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/examples)
set(generated)
foreach(document IN LISTS example_documents)
  get_filename_component(stem ${document} NAME_WE)
  list(APPEND generated ${generated_dir}/${stem}.cpp)
endforeach()
add_custom_command(OUTPUT ${generated}
  COMMAND tandem-codegen-generate --names-match-files -o ${generated_dir} ${example_documents}
  DEPENDS tandem-codegen-generate ${example_documents}
  COMMENT "Generating C++ for examples/behaviors")
tandem_add_behavior(tandem-codegen-examples SOURCES ${generated})
tandem_codegen_test_plugin(tandem-codegen-examples examples)

tandem_add_behavior(tandem-codegen-patrol-v1 SOURCES ${PROJECT_SOURCE_DIR}/examples/t02_compiled_behavior/patrol.cpp)
tandem_codegen_test_plugin(tandem-codegen-patrol-v1 patrol_v1)
tandem_add_behavior(tandem-codegen-patrol-v2 SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/data/patrol_v2/patrol.cpp)
tandem_codegen_test_plugin(tandem-codegen-patrol-v2 patrol_v2)

tandem_add_plugin(tandem-codegen-broken-tampered SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/broken_tampered.cpp)
tandem_codegen_test_plugin(tandem-codegen-broken-tampered broken_tampered)
tandem_add_plugin(tandem-codegen-broken-abi SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/broken_abi.cpp)
tandem_codegen_test_plugin(tandem-codegen-broken-abi broken_abi)
tandem_add_plugin(tandem-codegen-state-plugin SOURCES ${PROJECT_SOURCE_DIR}/examples/plugin/rescue_states.cpp)
tandem_codegen_test_plugin(tandem-codegen-state-plugin rescue_states)

file(GLOB CODEGEN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
tandem_test(tandem-codegen-tests SOURCES ${CODEGEN_TESTS} LIBS tandem_codegen tandem_states LABELS codegen)
add_dependencies(tandem-codegen-tests ${TANDEM_CODEGEN_TEST_PLUGINS})
# The examples use the simulated site's states too: its plugin is loaded when it is built.
if(TARGET tandem_sim_states)
  add_dependencies(tandem-codegen-tests tandem_sim_states)
  target_compile_definitions(tandem-codegen-tests PRIVATE TANDEM_SIM_PLUGIN_DIR="${TANDEM_SIM_PLUGIN_DIR}")
endif()
target_compile_definitions(tandem-codegen-tests PRIVATE
  TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TANDEM_CODEGEN_PLUGIN_DIR="${TANDEM_CODEGEN_PLUGIN_DIR}"
  TANDEM_CODEGEN_PLUGIN_SUFFIX="${CMAKE_SHARED_MODULE_SUFFIX}")

# The package test: generated sources and the tutorial built against an installed Tandem.
add_executable(tandem-codegen-probe ${CMAKE_CURRENT_SOURCE_DIR}/probe.cpp)
target_link_libraries(tandem-codegen-probe PRIVATE tandem_codegen tandem_states)
add_dependencies(tandem-codegen-tests tandem-codegen-probe)
set(package_flags "")
if(TANDEM_SANITIZE)
  set(package_flags "-fsanitize=address,undefined -fno-omit-frame-pointer")
endif()
add_test(NAME tandem-codegen-package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package
    -DGENERATE=$<TARGET_FILE:tandem-codegen-generate>
    -DPROBE=$<TARGET_FILE:tandem-codegen-probe>
    -DGENERATOR=${CMAKE_GENERATOR}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DCXX_FLAGS=${package_flags}"
    -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/package.cmake)
set_tests_properties(tandem-codegen-package PROPERTIES LABELS "codegen;package" TIMEOUT 900 RUN_SERIAL TRUE)

# `tandem codegen` end to end, when the command is built.
if(TARGET tandem)
  add_test(NAME tandem-codegen-cli
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:tandem> ${PROJECT_SOURCE_DIR} ${TANDEM_CODEGEN_PLUGIN_DIR})
  set_tests_properties(tandem-codegen-cli PROPERTIES LABELS "codegen;apps" TIMEOUT 300)
endif()
