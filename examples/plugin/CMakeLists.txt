# A state plugin of your own, built against an installed Tandem:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<where Tandem is installed> && cmake --build build
#   TANDEM_PLUGIN_PATH=$PWD/build tandem states
cmake_minimum_required(VERSION 3.25)
project(rescue_states VERSION 1.0 LANGUAGES CXX)

find_package(Tandem 0.1 REQUIRED)

tandem_add_plugin(rescue_states SOURCES rescue_states.cpp)
