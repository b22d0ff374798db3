cmake_minimum_required(VERSION 3.22)
project(odamot VERSION 0.1.0 LANGUAGES C CXX)

# One project, one library per module (odamot_<name>, alias odamot::<name>),
# one executable per process. See docs/architecture.md for the layering.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ODAMOT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ODAMOT_BUILD_TESTS "Build the unit and integration tests" ON)
option(ODAMOT_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(ODAMOT_FUZZ "Build the libFuzzer targets (clang; its own build tree: ./odamot fuzz)" OFF)
set(ODAMOT_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "Read-only shared data (paper, KITTI, models); tests skip when it is absent")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(OdamotModule)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio video
             ximgproc optflow saliency dpm dnn highgui)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(LCM REQUIRED)
find_package(Java 11 REQUIRED COMPONENTS Development)

if(ODAMOT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(ODAMOT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# The helpers of tests/support (header-only) and where ../shared is, for the
# tests and the benchmarks.
add_library(odamot_shared_data INTERFACE)
add_library(odamot::shared_data ALIAS odamot_shared_data)
target_include_directories(odamot_shared_data INTERFACE ${CMAKE_SOURCE_DIR}/tests/support/include)
get_filename_component(_shared_abs "${ODAMOT_SHARED_DIR}" ABSOLUTE)
target_compile_definitions(odamot_shared_data INTERFACE ODAMOT_SHARED_DIR="${_shared_abs}")

if(ODAMOT_BUILD_TESTS)
  # Shared helpers for every test binary (e.g. skipping when ../shared is absent).
  add_library(odamot_test_support INTERFACE)
  add_library(odamot::test_support ALIAS odamot_test_support)
  target_link_libraries(odamot_test_support INTERFACE odamot::shared_data)
  target_compile_definitions(odamot_test_support INTERFACE ODAMOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             ODAMOT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # gtest's main with a temporary folder per test process (tests/support/src/test_main.cpp).
  add_library(odamot_test_main STATIC ${CMAKE_SOURCE_DIR}/tests/support/src/test_main.cpp)
  target_link_libraries(odamot_test_main PUBLIC GTest::gtest)
  odamot_target_defaults(odamot_test_main)
endif()

add_subdirectory(lcmtypes)
add_subdirectory(modules)
add_subdirectory(apps)
add_subdirectory(fuzz)
if(ODAMOT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
