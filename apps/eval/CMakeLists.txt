# odamot-eval (./odamot eval) and its view of a recorded run's tracks as
# evaluator boxes, kept in a library so the log path is tested on logs written
# by the test itself.
add_library(odamot_eval_logged_boxes STATIC logged_boxes.cpp)
target_include_directories(odamot_eval_logged_boxes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(odamot_eval_logged_boxes PUBLIC odamot::eval PRIVATE odamot::node_support)
odamot_target_defaults(odamot_eval_logged_boxes)

odamot_add_app(odamot-eval SOURCES main.cpp LIBS odamot_eval_logged_boxes odamot_tool_support)

odamot_add_tests(eval_app SOURCES tests/logged_boxes_test.cpp LIBS odamot_eval_logged_boxes odamot::lcmtypes)
