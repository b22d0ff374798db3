# Helpers that give every module, app and test the same shape.

set(ODAMOT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

function(odamot_target_defaults target)
  target_compile_options(${target} PRIVATE ${ODAMOT_WARNINGS})
  if(ODAMOT_SANITIZE)
    # UBSan's vptr check is off: it misfires inside LCM's own callback
    # trampoline (lcm-cpp-impl.hpp, LCMMHUntypedSubscription::cb_func) on
    # every received message, even in a 12-line program that only subscribes
    # and publishes on memq:// against the wheel's liblcm.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(ODAMOT_FUZZ)
    # Coverage for libFuzzer in every library, ASan and UBSan to turn memory
    # errors and undefined behaviour into findings (the fuzz targets add
    # -fsanitize=fuzzer at link time).
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr
                                             -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# odamot_add_module(<name> [SOURCES ...] [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates odamot_<name> (alias odamot::<name>) from modules/<name>/{include,src}.
# Without SOURCES, every modules/<name>/src/*.cpp is compiled, and the module's
# tests are modules/<name>/tests/*.cpp.
function(odamot_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS;TEST_LIBS" ${ARGN})
  if(NOT ARG_SOURCES)
    file(GLOB ARG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  endif()
  if(NOT ARG_SOURCES)
    message(STATUS "odamot: module ${name} has no sources yet; skipped")
    return()
  endif()
  set(target odamot_${name})
  add_library(${target} ${ARG_SOURCES})
  add_library(odamot::${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  odamot_target_defaults(${target})
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  if(test_sources)
    odamot_add_tests(${name} SOURCES ${test_sources} LIBS ${target} ${ARG_TEST_LIBS})
  endif()
endfunction()

# odamot_add_tests(<name> SOURCES ... [LIBS ...] [TIMEOUT s] [LABELS label...])
# One gtest binary per module; every TEST is a ctest test, with the given
# ctest labels (ctest -L resume runs the tests labelled resume).
function(odamot_add_tests name)
  if(NOT ODAMOT_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set(target test_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} odamot::test_support GTest::gtest GTest::gmock
                                          odamot_test_main)
  odamot_target_defaults(${target})
  set(label_properties)
  if(ARG_LABELS)
    # gtest_discover_tests writes each property as one value: the list goes joined.
    string(REPLACE ";" "\\;" labels "${ARG_LABELS}")
    set(label_properties LABELS "${labels}")
  endif()
  gtest_discover_tests(${target}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} ${label_properties}
    DISCOVERY_TIMEOUT 60)
endfunction()

# odamot_add_app(<exe-name> SOURCES ... [LIBS ...])
function(odamot_add_app name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  odamot_target_defaults(${name})
endfunction()
