# Installs the libraries, headers and the CMake package (find_package(Tandem)).
