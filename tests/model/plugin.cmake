# The plugin tests, included from tests/model/CMakeLists.txt:
# - test plugins built here as MODULE libraries (plugin_*.cpp), good and broken, all in one
#   directory that tests/model/plugin_test.cpp loads;
# - tandem-plugin-probe, which loads plugins and checks their states (plugin_probe.cpp);
# - tandem-plugin-package: installs Tandem into a temporary prefix, builds examples/plugin against
#   it with find_package(Tandem), and loads the result with the probe.
# Run as a script (cmake -P plugin.cmake -D...), this file is that package test.

if(CMAKE_SCRIPT_MODE_FILE)
  # ---- the package test ----
  foreach(var BUILD_DIR SOURCE_DIR WORK_DIR PROBE GENERATOR BUILD_TYPE CXX_COMPILER)
    if(NOT DEFINED ${var})
      message(FATAL_ERROR "plugin.cmake: -D${var}=... is missing")
    endif()
  endforeach()
  function(step what)
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT result EQUAL 0)
      message(FATAL_ERROR "${what} failed (${result}):\n${out}\n${err}")
    endif()
    message(STATUS "${what}: ok")
    set(step_output "${out}" PARENT_SCOPE)
  endfunction()

  set(prefix ${WORK_DIR}/prefix)
  set(build ${WORK_DIR}/build)
  file(REMOVE_RECURSE ${WORK_DIR})
  step("install Tandem into ${prefix}" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
  foreach(file lib/cmake/Tandem/TandemConfig.cmake lib/cmake/Tandem/TandemConfigVersion.cmake
               lib/cmake/Tandem/TandemTargets.cmake lib/cmake/Tandem/TandemPlugin.cmake
               include/tandem/core.hpp include/tandem/model/plugin.hpp lib/libtandem_core.a)
    if(NOT EXISTS ${prefix}/${file})
      message(FATAL_ERROR "the install did not put ${file} into the prefix")
    endif()
  endforeach()

  set(configure ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/plugin -B ${build} -G ${GENERATOR}
      -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
      -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
  if(CXX_FLAGS)
    list(APPEND configure "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
  endif()
  if(LAUNCHER)
    list(APPEND configure -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
  endif()
  step("configure examples/plugin with find_package(Tandem)" ${configure})
  file(STRINGS ${build}/CMakeCache.txt tandem_dir REGEX "^Tandem_DIR:")
  if(NOT tandem_dir MATCHES "${prefix}/lib/cmake/Tandem")
    message(FATAL_ERROR "examples/plugin found Tandem elsewhere than in the prefix: ${tandem_dir}")
  endif()
  step("build examples/plugin" ${CMAKE_COMMAND} --build ${build})
  if(NOT EXISTS ${build}/rescue_states.so)
    message(FATAL_ERROR "building examples/plugin made no rescue_states.so")
  endif()
  # Loaded from a directory given as an option, then through TANDEM_PLUGIN_PATH.
  step("load it with the plugin loader" ${PROBE} --path ${build} RescueCountdown=go RescueCheckBattery)
  message(STATUS "${step_output}")
  step("load it through TANDEM_PLUGIN_PATH"
       ${CMAKE_COMMAND} -E env TANDEM_PLUGIN_PATH=${WORK_DIR}/nowhere:${build} ${PROBE} RescueCountdown=go)

  # An application that embeds Tandem: Tandem::states and Tandem::model, their own dependencies
  # found again by the package, the generic states and the plugin in one registry.
  if(EXISTS ${prefix}/lib/libtandem_states.a AND EXISTS ${prefix}/lib/libtandem_model.a)
    set(app ${WORK_DIR}/app)
    file(WRITE ${app}/CMakeLists.txt [=[
cmake_minimum_required(VERSION 3.25)
project(tandem_app LANGUAGES CXX)
find_package(Tandem 0.1 REQUIRED COMPONENTS core states model)
add_executable(tandem_app main.cpp)
target_link_libraries(tandem_app PRIVATE Tandem::states Tandem::model)
]=])
    file(WRITE ${app}/main.cpp [=[
#include <cstdio>
#include <tandem/model/library.hpp>
#include <tandem/model/plugin.hpp>
#include <tandem/states/generic.hpp>
int main(int argc, char** argv) {
  tandem::StateRegistry registry;
  tandem::states::register_generic_states(registry);
  const auto report = tandem::model::load_plugins(registry, {argc > 1 ? argv[1] : "."});
  const tandem::Value library = tandem::model::library_to_json(registry);
  for (const auto& state : library["states"]) {
    std::printf("%s %s\n", state["name"].get<std::string>().c_str(), state["origin"].get<std::string>().c_str());
  }
  return report.ok() ? 0 : 1;
}
]=])
    string(REPLACE "examples/plugin" "app" app_configure "${configure}")
    list(TRANSFORM app_configure REPLACE "^${build}$" "${app}/build")
    list(TRANSFORM app_configure REPLACE "^${SOURCE_DIR}/app$" "${app}")
    step("configure an application with Tandem::states and Tandem::model" ${app_configure})
    step("build the application" ${CMAKE_COMMAND} --build ${app}/build)
    step("run the application" ${app}/build/tandem_app ${build})
    foreach(expected "Calculation built-in" "RescueCountdown ${build}/rescue_states.so")
      string(FIND "${step_output}" "${expected}" at)
      if(at EQUAL -1)
        message(FATAL_ERROR "the application's library lacks '${expected}':\n${step_output}")
      endif()
    endforeach()
  endif()
  return()
endif()

# ---- the targets ----
if(NOT TARGET tandem-model-tests OR NOT COMMAND tandem_add_plugin)
  return()
endif()
set(TANDEM_TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
set(test_plugins
  alpha_states:plugin_alpha.cpp
  beta_states:plugin_beta.cpp
  broken_empty:plugin_empty.cpp
  broken_layout:plugin_layout.cpp
  broken_no_entry:plugin_no_entry.cpp
  broken_nonsense:plugin_nonsense.cpp
  broken_throwing:plugin_throwing.cpp
  broken_wrong_abi:plugin_wrong_abi.cpp
  zeta_duplicate:plugin_duplicate.cpp)
foreach(entry IN LISTS test_plugins)
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 name)
  list(GET entry 1 source)
  tandem_add_plugin(tandem-test-plugin-${name} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${source})
  set_target_properties(tandem-test-plugin-${name} PROPERTIES
    OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY ${TANDEM_TEST_PLUGIN_DIR})
  target_include_directories(tandem-test-plugin-${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(tandem-model-tests tandem-test-plugin-${name})
endforeach()
target_compile_definitions(tandem-model-tests PRIVATE
  TANDEM_TEST_PLUGIN_DIR="${TANDEM_TEST_PLUGIN_DIR}"
  TANDEM_TEST_PLUGIN_SUFFIX="${CMAKE_SHARED_MODULE_SUFFIX}")

add_executable(tandem-plugin-probe ${CMAKE_CURRENT_SOURCE_DIR}/plugin_probe.cpp)
target_link_libraries(tandem-plugin-probe PRIVATE tandem_model)

set(package_flags "")
if(TANDEM_SANITIZE)
  set(package_flags "-fsanitize=address,undefined -fno-omit-frame-pointer")
endif()
add_test(NAME tandem-plugin-package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/plugin-package
    -DPROBE=$<TARGET_FILE:tandem-plugin-probe>
    -DGENERATOR=${CMAKE_GENERATOR}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DCXX_FLAGS=${package_flags}"
    -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/plugin.cmake)
set_tests_properties(tandem-plugin-package PROPERTIES LABELS "model;package" TIMEOUT 900 RUN_SERIAL TRUE)
