# Programs built against the installed lvsim package (docs/api.md):
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-examples
cmake_minimum_required(VERSION 3.25)
project(lvsim_examples LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(lvsim 0.1 REQUIRED)

# (a) A case through the API to the standard run file.
add_executable(run_case run_case.cpp)
target_link_libraries(run_case PRIVATE lvsim::io)

# (b) A user's own integrator (classical RK4) plugged into the Integrator interface.
add_executable(rk4_integrator rk4_integrator.cpp)
target_link_libraries(rk4_integrator PRIVATE lvsim::io)
