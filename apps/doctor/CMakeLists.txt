# odamot-doctor (./odamot doctor): the machine against what a profile's
# process set needs. The verdicts are a library of their own, tested on given
# values; the app measures the machine.
add_library(odamot_doctor_checks STATIC checks.cpp)
target_include_directories(odamot_doctor_checks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
odamot_target_defaults(odamot_doctor_checks)

odamot_add_app(odamot-doctor SOURCES main.cpp LIBS odamot_doctor_checks odamot::node_support odamot_tool_support)

odamot_add_tests(doctor SOURCES tests/checks_test.cpp LIBS odamot_doctor_checks)
