cmake_minimum_required(VERSION 3.20)
project(postcapture VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(POSTCAPTURE_TESTS "Build the GoogleTest suite" ON)
option(POSTCAPTURE_PYTHON "Build the Python extension" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED COMPONENTS cvode)
find_package(tomlplusplus REQUIRED)

# The shipped scenario files, built into the core so that every front end loads
# them by name (configure reruns when one changes).
set(POSTCAPTURE_SHIPPED_SCENARIOS "")
file(GLOB SHIPPED_SCENARIO_FILES ${CMAKE_CURRENT_SOURCE_DIR}/python/postcapture/scenarios/*.toml)
list(SORT SHIPPED_SCENARIO_FILES)
foreach(file ${SHIPPED_SCENARIO_FILES})
  get_filename_component(name ${file} NAME_WE)
  file(READ ${file} text)
  string(APPEND POSTCAPTURE_SHIPPED_SCENARIOS "      {\"${name}\", R\"postcapture_toml(${text})postcapture_toml\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
endforeach()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/shipped_scenarios.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_scenarios.cpp @ONLY)

# The core: one static library that every front end (Python, CLI, C API) links.
file(GLOB POSTCAPTURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/*.cpp)
add_library(postcapture_core STATIC ${POSTCAPTURE_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_scenarios.cpp)
target_include_directories(postcapture_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src)
target_link_libraries(postcapture_core PUBLIC Eigen3::Eigen SUNDIALS::cvode PRIVATE tomlplusplus::tomlplusplus)
target_compile_options(postcapture_core PRIVATE -Wall -Wextra)
target_compile_definitions(postcapture_core PUBLIC POSTCAPTURE_VERSION="${PROJECT_VERSION}")

# Command-line front end: reads a scenario file, writes the CSV of the run.
find_package(CLI11 CONFIG REQUIRED)
add_executable(postcapture-sim ${CMAKE_CURRENT_SOURCE_DIR}/cpp/app/postcapture_sim.cpp)
target_link_libraries(postcapture-sim PRIVATE postcapture_core CLI11::CLI11)
# pip installs it beside the Python scripts (on PATH); a plain CMake install into bin/.
if(SKBUILD)
  install(TARGETS postcapture-sim RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR})
else()
  install(TARGETS postcapture-sim RUNTIME DESTINATION bin)
endif()

# Fixed-step C API benchmark (steps per second for scenarios 1 and 3).
add_executable(bench_capi ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_capi.cpp)
target_link_libraries(bench_capi PRIVATE postcapture_core)
target_compile_definitions(bench_capi PRIVATE
  POSTCAPTURE_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/python/postcapture/scenarios")

# Integrator cost against the modes per link (scenario-1 arm, 60 s).
add_executable(bench_solver ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_solver.cpp)
target_link_libraries(bench_solver PRIVATE postcapture_core)
target_compile_definitions(bench_solver PRIVATE
  POSTCAPTURE_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/python/postcapture/scenarios")

# libFuzzer harness of the scenario reader (clang; make libfuzz sets the sanitizer flags).
option(POSTCAPTURE_LIBFUZZER "Build the libFuzzer harness of the scenario reader" OFF)
if(POSTCAPTURE_LIBFUZZER)
  add_executable(scenario_fuzzer ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/scenario_fuzzer.cpp)
  target_link_libraries(scenario_fuzzer PRIVATE postcapture_core)
  target_compile_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
endif()

if(POSTCAPTURE_PYTHON)
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/python/*.cpp)
  pybind11_add_module(_core ${BINDING_SOURCES})
  target_link_libraries(_core PRIVATE postcapture_core)
  install(TARGETS _core DESTINATION postcapture)
endif()

if(POSTCAPTURE_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp/test_*.cpp)
  add_executable(postcapture_tests ${TEST_SOURCES})
  target_include_directories(postcapture_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp)
  target_link_libraries(postcapture_tests PRIVATE postcapture_core GTest::gtest_main)
  target_compile_definitions(postcapture_tests PRIVATE
    POSTCAPTURE_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/python/postcapture/scenarios"
    POSTCAPTURE_SIM_EXE="$<TARGET_FILE:postcapture-sim>")
  add_dependencies(postcapture_tests postcapture-sim)
  include(GoogleTest)
  gtest_discover_tests(postcapture_tests DISCOVERY_TIMEOUT 60)

  # pc_step must not allocate: counted by malloc/operator new replacements that
  # would disturb other tests, hence its own binary.
  add_executable(capi_no_alloc ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp/capi_no_alloc.cpp)
  target_link_libraries(capi_no_alloc PRIVATE postcapture_core)
  add_test(NAME capi_no_alloc COMMAND capi_no_alloc
           ${CMAKE_CURRENT_SOURCE_DIR}/python/postcapture/scenarios/scenario1.toml
           ${CMAKE_CURRENT_SOURCE_DIR}/python/postcapture/scenarios/scenario2.toml)

  # The executable against the installed Python package (make test installs it
  # before running ctest): same scenario, same fixed-step integrator, 1e-9.
  if(POSTCAPTURE_PYTHON)
    add_test(NAME sim_vs_python_package
             COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/python/sim_vs_package.py
                     $<TARGET_FILE:postcapture-sim>)
  endif()

  # The C example: an external PD loop at 100 Hz through the C API.
  add_executable(pd_loop ${CMAKE_CURRENT_SOURCE_DIR}/examples/pd_loop.c)
  target_link_libraries(pd_loop PRIVATE postcapture_core m)
  set_target_properties(pd_loop PROPERTIES LINKER_LANGUAGE CXX)
  add_test(NAME example_pd_loop COMMAND pd_loop
           ${CMAKE_CURRENT_SOURCE_DIR}/python/postcapture/scenarios/scenario1.toml 30)
endif()
