# odamot-launch (./odamot launch <profile>): the process set of a launch profile.
add_library(odamot_launch STATIC launch_config.cpp launcher.cpp managed_process.cpp status_board.cpp)
target_include_directories(odamot_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(odamot_launch PUBLIC odamot::transport odamot::process)
odamot_target_defaults(odamot_launch)
odamot_add_app(odamot-launch SOURCES main.cpp LIBS odamot_launch odamot_tool_support)
odamot_add_tests(launch SOURCES tests/launch_config_test.cpp LIBS odamot_launch)
