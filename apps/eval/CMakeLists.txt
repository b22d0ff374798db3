# odamot-eval (./odamot eval) and its LCM log reader, kept in a library so the
# log path is tested on logs written by the test itself.
add_library(odamot_eval_tracklog STATIC track_log.cpp)
target_include_directories(odamot_eval_tracklog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(odamot_eval_tracklog PUBLIC odamot::eval odamot::lcmtypes)
odamot_target_defaults(odamot_eval_tracklog)

odamot_add_app(odamot-eval SOURCES main.cpp LIBS odamot_eval_tracklog)

odamot_add_tests(eval_app SOURCES tests/track_log_test.cpp LIBS odamot_eval_tracklog)
