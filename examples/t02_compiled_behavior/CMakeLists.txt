# Tutorial 2: from a document to a running compiled behavior (README.md).
# Standalone, against an installed Tandem:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<where Tandem is installed> && cmake --build build
# builds the behavior plugin build/patrol.so. Inside Tandem's build it also builds the program that
# runs it, t02_compiled_behavior (it needs Tandem's engine, which is not installed).
if(NOT COMMAND tandem_add_behavior)
  if(TARGET tandem_core)
    include(${PROJECT_SOURCE_DIR}/cmake/TandemBehavior.cmake)
  else()
    cmake_minimum_required(VERSION 3.25)
    project(patrol LANGUAGES CXX)
    find_package(Tandem 0.1 REQUIRED)
  endif()
endif()

tandem_add_behavior(patrol SOURCES patrol.cpp)

if(TARGET tandem_codegen AND TARGET tandem_states)
  add_executable(t02_compiled_behavior run_compiled.cpp)
  target_link_libraries(t02_compiled_behavior PRIVATE tandem_codegen tandem_states)
  target_compile_definitions(t02_compiled_behavior PRIVATE TANDEM_TUTORIAL_PLUGIN="$<TARGET_FILE:patrol>")
  add_dependencies(t02_compiled_behavior patrol)
endif()
