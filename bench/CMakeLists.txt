# One benchmark binary, build/bin/tandem-bench; each component adds a <component>_bench.cpp.
# Benchmarks are never run as tests: the machines are shared and noisy.
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
add_executable(tandem-bench ${BENCH_SOURCES})
target_include_directories(tandem-bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(tandem-bench PRIVATE benchmark::benchmark benchmark::benchmark_main)
foreach(lib tandem_core tandem_states tandem_model tandem_link tandem_engine)
  if(TARGET ${lib})
    target_link_libraries(tandem-bench PRIVATE ${lib})
  endif()
endforeach()
