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

# The core: one static library that every front end (Python, CLI, C API) links.
file(GLOB POSTCAPTURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/*.cpp)
add_library(postcapture_core STATIC ${POSTCAPTURE_SOURCES})
target_include_directories(postcapture_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src)
target_link_libraries(postcapture_core PUBLIC Eigen3::Eigen SUNDIALS::cvode)
target_compile_options(postcapture_core PRIVATE -Wall -Wextra)
target_compile_definitions(postcapture_core PUBLIC POSTCAPTURE_VERSION="${PROJECT_VERSION}")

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
  include(GoogleTest)
  gtest_discover_tests(postcapture_tests DISCOVERY_TIMEOUT 60)
endif()
