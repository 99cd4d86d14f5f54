# One directory per component of docs/architecture.md; dependencies point down only:
# core <- states, model <- engine, link <- ocs <- apps.
foreach(component core states model sim engine codegen link onboard ocs testing)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
