# What the pipeline nodes share: the conversions between odamot::pipeline's
# value types and the LCM messages, the nodes' main() around their stage, and
# the reader of recorded TRACKS (result files, overlays), and how tracks are drawn
# (odamot-overlay, odamot-view).
add_library(odamot_node_support STATIC src/conversions.cpp src/node_main.cpp src/stage_timing.cpp src/track_drawing.cpp
                                       src/track_log.cpp)
add_library(odamot::node_support ALIAS odamot_node_support)
target_include_directories(odamot_node_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(odamot_node_support PUBLIC odamot::pipeline odamot::transport odamot::io opencv_imgcodecs opencv_imgproc)
odamot_target_defaults(odamot_node_support)

odamot_add_tests(node_support SOURCES tests/conversions_test.cpp tests/track_log_test.cpp LIBS odamot::node_support)
