file(GLOB MODEL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(MODEL_TESTS)
  tandem_test(tandem-model-tests SOURCES ${MODEL_TESTS} LIBS tandem_model LABELS model)
endif()
