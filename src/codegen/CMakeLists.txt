# codegen: behaviors as compiled C++ (paper, Section VI.C). The generator (document -> source with
# manual sections, and back), and the loader of behavior plugins with the Preparation that starts
# and switches compiled behaviors on the executive. Generated code itself needs Tandem::core only.
add_library(tandem_codegen
  compiled.cpp
  generate.cpp
  sections.cpp
)
add_library(Tandem::codegen ALIAS tandem_codegen)
target_link_libraries(tandem_codegen PUBLIC tandem_model tandem_engine PRIVATE ${CMAKE_DL_LIBS})
