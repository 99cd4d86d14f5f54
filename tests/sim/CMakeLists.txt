# The simulated site: the world model (site files, driving, replanning, arm, camera), and the
# capability states loaded from the real plugin with dlopen, running the paper's mission.
if(NOT TARGET tandem_sim)
  return()
endif()
file(GLOB SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
tandem_test(tandem-sim-tests SOURCES ${SIM_TESTS} LIBS tandem_sim tandem_model tandem_states LABELS sim)
add_dependencies(tandem-sim-tests tandem_sim_states)
target_compile_definitions(tandem-sim-tests PRIVATE
  TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TANDEM_SIM_PLUGIN_DIR="${TANDEM_SIM_PLUGIN_DIR}")

# tandem demo as processes: the paper's Fig. 5 over the real link, without the operator, another site.
if(TARGET tandem)
  add_test(NAME sim.demo COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/demo_test.sh $<TARGET_FILE:tandem>
                                 ${PROJECT_SOURCE_DIR})
  set_tests_properties(sim.demo PROPERTIES LABELS sim TIMEOUT 900)
endif()
