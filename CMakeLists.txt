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
option(LVSIM_BUILD_TESTS "Build the tests in tests/ (GoogleTest)" ON)
option(LVSIM_SLOW_TESTS "Also the slow tests: the reference flight, the studies, the installed package" ON)
option(LVSIM_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
# libFuzzer harnesses (fuzz/), clang only: coverage instrumentation on all code. The sanitized
# build (scripts/configure-sanitized.sh) has them beside the tests; scripts/fuzz.sh runs them.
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
find_package(Spectra 1.0 REQUIRED)  # header-only: the lowest beam modes by shift-invert Lanczos
find_package(Threads REQUIRED)      # the Data Program computes its nodes on a thread pool
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C HL)
include(GNUInstallDirs)

# Provenance compiled into the program: version and git commit of the source tree, refreshed at
# every build (cmake/version.cmake rewrites the header only when the commit changes).
add_custom_target(lvsim_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/lvsim/version.hpp
          -DVERSION=${PROJECT_VERSION} -DCOMPILER_ID=${CMAKE_CXX_COMPILER_ID}
          -DCOMPILER_VERSION=${CMAKE_CXX_COMPILER_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/lvsim/version.hpp
  COMMENT "lvsim version header" VERBATIM)

# Headers are included as "lvsim/<layer>/x.hpp", in the build tree through a link lvsim -> src
# (include/), installed under <prefix>/include/lvsim/<layer>/.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/include)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/include/lvsim SYMBOLIC)

# Model: physics only (Eigen); knows nothing of SUNDIALS, TOML or HDF5.
file(GLOB LVSIM_MODEL_SRC CONFIGURE_DEPENDS src/model/*.cpp)
add_library(lvsim_model STATIC ${LVSIM_MODEL_SRC})
target_include_directories(lvsim_model PUBLIC $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Spectra is used inside beam.cpp only (header-only): not part of the installed interface.
target_link_libraries(lvsim_model PUBLIC Eigen3::Eigen Threads::Threads PRIVATE $<BUILD_INTERFACE:Spectra::Spectra>)

# Solvers: integration (SUNDIALS CVODE, KLU, RKG); knows nothing of file formats.
file(GLOB LVSIM_SOLVERS_SRC CONFIGURE_DEPENDS src/solvers/*.cpp)
add_library(lvsim_solvers STATIC ${LVSIM_SOLVERS_SRC})
# solvers/fast_serial_ops.cpp (SUNDIALS' vector and dense kernels): -O3 vectorises the element-wise
# loops; results unchanged (no FMA contraction, and floating-point sums are never reordered).
set_source_files_properties(src/solvers/fast_serial_ops.cpp PROPERTIES COMPILE_OPTIONS -O3)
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
add_dependencies(lvsim_io lvsim_version)  # the provenance attributes record the version and commit

# Studies: grids of runs built from a case, compared through run files (above io).
file(GLOB LVSIM_STUDY_SRC CONFIGURE_DEPENDS src/study/*.cpp)
add_library(lvsim_study STATIC ${LVSIM_STUDY_SRC})
target_link_libraries(lvsim_study PUBLIC lvsim_io)

# The command-line program wires them.
file(GLOB LVSIM_CLI_SRC CONFIGURE_DEPENDS src/cli/*.cpp)
add_library(lvsim_cli STATIC ${LVSIM_CLI_SRC})
# Most of a subcommand's compile time is the header-only CLI11: compiled in two batches (one per
# core of CI's machines) rather than once per file.
set_target_properties(lvsim_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 5)
target_link_libraries(lvsim_cli PUBLIC lvsim_study CLI11::CLI11)
add_dependencies(lvsim_cli lvsim_version)
# `lvsim study` runs validation/study_report.py from the source tree for its figures and report.
target_compile_definitions(lvsim_cli PRIVATE LVSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(lvsim src/main.cpp)
target_link_libraries(lvsim PRIVATE lvsim_cli)

# The CMake package: find_package(lvsim) gives lvsim::model, lvsim::solvers, lvsim::sim, lvsim::io,
# lvsim::study, lvsim::cli and the program lvsim::lvsim (examples/ builds against it).
set(LVSIM_LIBRARIES lvsim_model lvsim_solvers lvsim_sim lvsim_io lvsim_study lvsim_cli)
foreach(lib ${LVSIM_LIBRARIES})
  string(REPLACE "lvsim_" "" short ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${short})
endforeach()
install(TARGETS lvsim ${LVSIM_LIBRARIES} EXPORT lvsimTargets)
install(DIRECTORY src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lvsim FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_BINARY_DIR}/generated/lvsim/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lvsim)
set(LVSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lvsim)
install(EXPORT lvsimTargets NAMESPACE lvsim:: DESTINATION ${LVSIM_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/lvsimConfig.cmake.in ${CMAKE_BINARY_DIR}/lvsimConfig.cmake
  INSTALL_DESTINATION ${LVSIM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/lvsimConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/lvsimConfig.cmake ${CMAKE_BINARY_DIR}/lvsimConfigVersion.cmake
  DESTINATION ${LVSIM_CMAKE_DIR})

if(LVSIM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  # Tests live in folders that mirror src/ (tests/model, solvers, sim, io, study, cli):
  # a test in tests/<layer>/ links lvsim_<layer>, the smallest library that has what it includes
  # (tests/cli/check_layers.sh keeps it from including a layer above). ctest labels, one per test
  # (gtest_discover_tests would split a list into property names): unit (GoogleTest programs), cli
  # (command-level scripts), study (the study commands), slow (the reference vehicle's Data Program
  # or flight, many runs) and package (install + examples/). The sanitizer pass
  # (scripts/test.sh --sanitize) builds without the slow and package tests (LVSIM_SLOW_TESTS=OFF).
  set(LVSIM_SLOW_TESTS_LIST test_trim_reference test_arkode test_saturn_v check_study check_study_reference check_study_stiffness
      check_coefficients_reference
      check_cross_validation)
  # lvsim_label(NAME KIND OUT): OUT = the test's label, or "" if it is not built in this configuration.
  function(lvsim_label name kind out)
    if(name STREQUAL check_examples)
      set(label package)
    elseif(name IN_LIST LVSIM_SLOW_TESTS_LIST)
      set(label slow)
    elseif(name MATCHES "study")
      set(label study)
    else()
      set(label ${kind})
    endif()
    if(NOT LVSIM_SLOW_TESTS AND label MATCHES "^(slow|package)$")
      set(label "")
    endif()
    set(${out} "${label}" PARENT_SCOPE)
  endfunction()
  foreach(layer model solvers sim io study cli)
    file(GLOB layer_tests CONFIGURE_DEPENDS tests/${layer}/test_*.cpp)
    foreach(src ${layer_tests})
      get_filename_component(name ${src} NAME_WE)
      lvsim_label(${name} unit label)
      if(NOT label)
        continue()
      endif()
      add_executable(${name} ${src})
      target_include_directories(${name} PRIVATE tests)
      target_link_libraries(${name} PRIVATE lvsim_${layer} GTest::gtest_main)
      target_compile_definitions(${name} PRIVATE
        LVSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" LVSIM_BINARY="$<TARGET_FILE:lvsim>")
      gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
    endforeach()
  endforeach()
  # Command-level tests (bad-input corpora, HDF5 readers, the commands) are shell scripts in tests/cli/.
  file(GLOB LVSIM_SCRIPT_TESTS CONFIGURE_DEPENDS tests/cli/check_*.sh)
  foreach(script ${LVSIM_SCRIPT_TESTS})
    get_filename_component(name ${script} NAME_WE)
    lvsim_label(${name} cli label)
    if(label)
      add_test(NAME ${name} COMMAND bash ${script} $<TARGET_FILE:lvsim> ${CMAKE_SOURCE_DIR})
      set_tests_properties(${name} PROPERTIES LABELS ${label} SKIP_RETURN_CODE 77)  # 77: skipped (a script says why)
    endif()
  endforeach()
endif()

if(LVSIM_FUZZ)
  file(GLOB LVSIM_FUZZ_SRC CONFIGURE_DEPENDS fuzz/fuzz_*.cpp)
  foreach(src ${LVSIM_FUZZ_SRC})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE lvsim_io)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(${name} PRIVATE LVSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endforeach()
endif()

if(LVSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB LVSIM_BENCH_SRC CONFIGURE_DEPENDS bench/bench_*.cpp)
  foreach(src ${LVSIM_BENCH_SRC})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE lvsim_cli benchmark::benchmark_main)
    target_compile_definitions(${name} PRIVATE LVSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endforeach()
  # lvsim's right-hand side at given states, the reference bench/scipy_peer.py checks itself
  # against (tests/cli/check_scipy_peer_rhs.sh); not a Google Benchmark.
  add_executable(rhs_probe bench/rhs_probe.cpp)
  target_link_libraries(rhs_probe PRIVATE lvsim_io)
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
