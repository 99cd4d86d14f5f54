# The package test of compiled behaviors (run as a script: cmake -P package.cmake -D...): installs
# Tandem into a temporary prefix, generates sources for two examples with the CMakeLists.txt that
# `tandem codegen` writes, builds them and the tutorial (examples/t02_compiled_behavior, standalone)
# with find_package(Tandem) and tandem_add_behavior(), and runs the plugins with the probe.
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR GENERATE PROBE GENERATOR BUILD_TYPE CXX_COMPILER)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "package.cmake: -D${var}=... is missing")
  endif()
endforeach()
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${what} failed (${result}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok ${out}")
endfunction()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
step("install Tandem into ${prefix}" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file lib/cmake/Tandem/TandemBehavior.cmake include/tandem/codegen/behavior_plugin.hpp)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "the install did not put ${file} into the prefix")
  endif()
endforeach()

set(project ${WORK_DIR}/generated)
step("generate two examples with a CMakeLists.txt" ${GENERATE} --cmake -o ${project}
     ${SOURCE_DIR}/examples/behaviors/hello_world.yaml ${SOURCE_DIR}/examples/behaviors/watch_battery.yaml)
file(COPY ${SOURCE_DIR}/examples/t02_compiled_behavior/ DESTINATION ${WORK_DIR}/tutorial)

foreach(dir generated tutorial)
  set(configure ${CMAKE_COMMAND} -S ${WORK_DIR}/${dir} -B ${WORK_DIR}/${dir}/build -G ${GENERATOR}
      -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
      -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
  if(CXX_FLAGS)
    list(APPEND configure "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
  endif()
  if(LAUNCHER)
    list(APPEND configure -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
  endif()
  step("configure ${dir} with find_package(Tandem)" ${configure})
  file(STRINGS ${WORK_DIR}/${dir}/build/CMakeCache.txt tandem_dir REGEX "^Tandem_DIR:")
  if(NOT tandem_dir MATCHES "${prefix}/lib/cmake/Tandem")
    message(FATAL_ERROR "${dir} found Tandem elsewhere than in the prefix: ${tandem_dir}")
  endif()
  step("build ${dir}" ${CMAKE_COMMAND} --build ${WORK_DIR}/${dir}/build)
endforeach()

step("run Hello World from the generated project" ${PROBE} ${project}/build/behaviors.so "Hello World")
step("run Watch Battery from the generated project" ${PROBE} ${project}/build/behaviors.so "Watch Battery")
step("run the tutorial's Patrol" ${PROBE} ${WORK_DIR}/tutorial/build/patrol.so Patrol)
