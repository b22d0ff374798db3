# Message types (package odamot), generated at build time for C++ (header-only
# target odamot::lcmtypes), Python (build/lcmtypes/python, on .venv's path) and
# Java (lcmtypes.jar, for lcm-spy).
file(GLOB ODAMOT_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
include(OdamotLcmTypes)
odamot_lcm_generate(
  PACKAGE odamot
  FILES ${ODAMOT_LCM_FILES}
  CPP_TARGET odamot_lcmtypes
  JAR lcmtypes.jar)
add_library(odamot::lcmtypes ALIAS odamot_lcmtypes)

odamot_add_tests(lcmtypes
  SOURCES tests/roundtrip_test.cpp
  LIBS odamot::lcmtypes)
if(TARGET test_lcmtypes)
  target_compile_definitions(test_lcmtypes PRIVATE
    ODAMOT_FINGERPRINTS_FILE="${CMAKE_CURRENT_SOURCE_DIR}/fingerprints.txt")
endif()
