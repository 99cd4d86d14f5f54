# model: behavior documents (parse, check, build, write), the state library's plugins and metadata.
find_package(yaml-cpp REQUIRED)
file(GLOB_RECURSE MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT MODEL_SOURCES)
  return()  # nothing built yet
endif()
add_library(tandem_model ${MODEL_SOURCES})
add_library(Tandem::model ALIAS tandem_model)
target_link_libraries(tandem_model PUBLIC tandem_core PRIVATE yaml-cpp ${CMAKE_DL_LIBS})
