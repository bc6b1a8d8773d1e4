cmake_minimum_required(VERSION 3.25)
project(lvsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(LVSIM_WERROR "Treat warnings as errors" ON)
option(LVSIM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(LVSIM_BENCH "Build the Google Benchmark programs in bench/" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
if(LVSIM_WERROR)
  add_compile_options(-Werror)
endif()
# Bitwise reproducibility: no fused multiply-add contraction, no fast-math.
add_compile_options(-ffp-contract=off)
if(LVSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(SUNDIALS 6.4 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Spectra 1.0 REQUIRED)  # header-only: the lowest beam modes by shift-invert Lanczos
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)  # the Data Program computes its nodes on a thread pool

# Provenance compiled into the program: version and git commit of the source tree, refreshed at
# every build (cmake/version.cmake rewrites the header only when the commit changes).
add_custom_target(lvsim_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/lvsim/version.hpp
          -DVERSION=${PROJECT_VERSION} -DCOMPILER_ID=${CMAKE_CXX_COMPILER_ID}
          -DCOMPILER_VERSION=${CMAKE_CXX_COMPILER_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/lvsim/version.hpp
  COMMENT "lvsim version header" VERBATIM)

# Model: physics only (Eigen); knows nothing of SUNDIALS, TOML or HDF5.
file(GLOB LVSIM_MODEL_SRC CONFIGURE_DEPENDS src/model/*.cpp)
add_library(lvsim_model STATIC ${LVSIM_MODEL_SRC})
target_include_directories(lvsim_model PUBLIC src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(lvsim_model PUBLIC Eigen3::Eigen Spectra::Spectra Threads::Threads)

# Solvers: integration (SUNDIALS CVODE, KLU, RKG); knows nothing of file formats.
file(GLOB LVSIM_SOLVERS_SRC CONFIGURE_DEPENDS src/solvers/*.cpp)
add_library(lvsim_solvers STATIC ${LVSIM_SOLVERS_SRC})
target_link_libraries(lvsim_solvers PUBLIC lvsim_model
  SUNDIALS::cvode_shared SUNDIALS::kinsol_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
  SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared)

# IO: TOML input, CSV, HDF5 output, text listings.
file(GLOB LVSIM_IO_SRC CONFIGURE_DEPENDS src/io/*.cpp)
add_library(lvsim_io STATIC ${LVSIM_IO_SRC})
target_include_directories(lvsim_io PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(lvsim_io PUBLIC lvsim_model tomlplusplus::tomlplusplus
  ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES})

# The command-line program wires them.
file(GLOB LVSIM_CLI_SRC CONFIGURE_DEPENDS src/cli/*.cpp)
add_library(lvsim_cli STATIC ${LVSIM_CLI_SRC})
target_link_libraries(lvsim_cli PUBLIC lvsim_solvers lvsim_io CLI11::CLI11)
add_dependencies(lvsim_cli lvsim_version)
add_executable(lvsim src/main.cpp)
target_link_libraries(lvsim PRIVATE lvsim_cli)

enable_testing()
include(GoogleTest)
file(GLOB LVSIM_TESTS CONFIGURE_DEPENDS tests/test_*.cpp)
foreach(src ${LVSIM_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lvsim_cli GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LVSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" LVSIM_BINARY="$<TARGET_FILE:lvsim>")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endforeach()
# Command-level tests (bad-input corpora, HDF5 readers) are shell/python scripts in tests/.
file(GLOB LVSIM_SCRIPT_TESTS CONFIGURE_DEPENDS tests/check_*.sh)
foreach(script ${LVSIM_SCRIPT_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${script} $<TARGET_FILE:lvsim> ${CMAKE_SOURCE_DIR})
endforeach()

if(LVSIM_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB LVSIM_BENCH_SRC CONFIGURE_DEPENDS bench/bench_*.cpp)
  foreach(src ${LVSIM_BENCH_SRC})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE lvsim_cli benchmark::benchmark_main)
    target_compile_definitions(${name} PRIVATE LVSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endforeach()
endif()
