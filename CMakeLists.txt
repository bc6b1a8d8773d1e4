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
# libFuzzer harnesses (fuzz/); clang only, in its own build dir: scripts/fuzz.sh configures
# build-fuzz with CC=clang CXX=clang++ -DLVSIM_FUZZ=ON and runs them.
option(LVSIM_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; ASan + UBSan)" OFF)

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

if(LVSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LVSIM_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(SUNDIALS 6.4 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(GTest REQUIRED)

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
target_link_libraries(lvsim_model PUBLIC Eigen3::Eigen)

# Solvers: integration (SUNDIALS CVODE, KLU, RKG); knows nothing of file formats.
file(GLOB LVSIM_SOLVERS_SRC CONFIGURE_DEPENDS src/solvers/*.cpp)
add_library(lvsim_solvers STATIC ${LVSIM_SOLVERS_SRC})
target_link_libraries(lvsim_solvers PUBLIC lvsim_model
  SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::kinsol_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
  SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared)

# Simulation layer: problem, integrator choice, observer, solution (no file formats).
file(GLOB LVSIM_SIM_SRC CONFIGURE_DEPENDS src/sim/*.cpp)
add_library(lvsim_sim STATIC ${LVSIM_SIM_SRC})
target_link_libraries(lvsim_sim PUBLIC lvsim_solvers)

# IO: TOML input, CSV, HDF5 output, text listings.
file(GLOB LVSIM_IO_SRC CONFIGURE_DEPENDS src/io/*.cpp)
add_library(lvsim_io STATIC ${LVSIM_IO_SRC})
target_include_directories(lvsim_io PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(lvsim_io PUBLIC lvsim_sim tomlplusplus::tomlplusplus
  ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES})

# Studies: grids of runs built from a case, compared through run files (above io).
file(GLOB LVSIM_STUDY_SRC CONFIGURE_DEPENDS src/study/*.cpp)
add_library(lvsim_study STATIC ${LVSIM_STUDY_SRC})
target_link_libraries(lvsim_study PUBLIC lvsim_io)

# The command-line program wires them.
file(GLOB LVSIM_CLI_SRC CONFIGURE_DEPENDS src/cli/*.cpp)
add_library(lvsim_cli STATIC ${LVSIM_CLI_SRC})
target_link_libraries(lvsim_cli PUBLIC lvsim_study CLI11::CLI11)
add_dependencies(lvsim_cli lvsim_version)
# `lvsim study` runs validation/study_report.py from the source tree for its figures and report.
target_compile_definitions(lvsim_cli PRIVATE LVSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(lvsim src/main.cpp)
target_link_libraries(lvsim PRIVATE lvsim_cli)

enable_testing()
include(GoogleTest)
# ctest labels: unit (GoogleTest programs), cli (command-level scripts), or slow for the tests that
# run the reference vehicle's flight or many runs; the sanitizer pass leaves the slow ones out
# (scripts/test.sh --sanitize).
# A test gets one label (gtest_discover_tests would split a list into property names).
set(LVSIM_SLOW_TESTS test_trim_reference test_arkode check_study check_study_reference check_study_stiffness
    check_cross_validation)
function(lvsim_label name kind out)
  if(name IN_LIST LVSIM_SLOW_TESTS)
    set(${out} slow PARENT_SCOPE)
  else()
    set(${out} ${kind} PARENT_SCOPE)
  endif()
endfunction()
file(GLOB LVSIM_TESTS CONFIGURE_DEPENDS tests/test_*.cpp)
foreach(src ${LVSIM_TESTS})
  get_filename_component(name ${src} NAME_WE)
  lvsim_label(${name} unit labels)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lvsim_cli GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LVSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" LVSIM_BINARY="$<TARGET_FILE:lvsim>")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
endforeach()
# Command-level tests (bad-input corpora, HDF5 readers) are shell/python scripts in tests/.
file(GLOB LVSIM_SCRIPT_TESTS CONFIGURE_DEPENDS tests/check_*.sh)
foreach(script ${LVSIM_SCRIPT_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${script} $<TARGET_FILE:lvsim> ${CMAKE_SOURCE_DIR})
  lvsim_label(${name} cli labels)
  set_tests_properties(${name} PROPERTIES LABELS "${labels}")
endforeach()

if(LVSIM_FUZZ)
  # Only the readers and what they call (the model, for the Data Program on small vehicles): no
  # solvers, no HDF5 writers - the sanitized build is the slow part of CI's fuzz slice.
  add_library(lvsim_fuzz_readers STATIC src/io/errors.cpp src/io/input_limits.cpp src/io/number.cpp
    src/io/run_case.cpp src/io/toml_section.cpp src/io/units.cpp src/io/vehicle_toml.cpp src/io/wind_io.cpp)
  target_link_libraries(lvsim_fuzz_readers PUBLIC lvsim_model tomlplusplus::tomlplusplus)
  file(GLOB LVSIM_FUZZ_SRC CONFIGURE_DEPENDS fuzz/fuzz_*.cpp)
  foreach(src ${LVSIM_FUZZ_SRC})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE lvsim_fuzz_readers)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(${name} PRIVATE LVSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endforeach()
endif()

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

# The Python reader package (docs/python.md): importable from the build tree with
# PYTHONPATH=<build>/python (a link to the source), installed into Debian's dist-packages layout.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/python)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/python/lvsim ${CMAKE_BINARY_DIR}/python/lvsim SYMBOLIC)
find_package(Python3 QUIET COMPONENTS Interpreter)
if(Python3_FOUND)
  set(LVSIM_PYTHON_DEFAULT lib/python3.${Python3_VERSION_MINOR}/dist-packages)
else()
  set(LVSIM_PYTHON_DEFAULT lib/python3/dist-packages)
endif()
set(LVSIM_PYTHON_DIR ${LVSIM_PYTHON_DEFAULT} CACHE PATH "install directory of the lvsim Python package, relative to the prefix")
install(DIRECTORY python/lvsim DESTINATION ${LVSIM_PYTHON_DIR} PATTERN __pycache__ EXCLUDE)
