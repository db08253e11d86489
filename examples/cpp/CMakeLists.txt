# A program solving a model file with costate's installed package:
#   cmake --install build --prefix /opt/costate
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=/opt/costate && cmake --build build-example
#   build-example/solve_model examples/dadebo.yaml 400
cmake_minimum_required(VERSION 3.18)
project(costate_example LANGUAGES CXX)
find_package(costate 0.1 REQUIRED)
add_executable(solve_model main.cpp)
target_link_libraries(solve_model PRIVATE costate::costate)
