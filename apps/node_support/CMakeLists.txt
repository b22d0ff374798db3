# What the pipeline nodes share: the conversions between odamot::pipeline's
# value types and the LCM messages, the image_t codec (also the player's), the
# checks that a producer ran the same profile, the nodes' main() around their
# stage, the reader of recorded TRACKS (result files, overlays, eval), tracks
# that stand still, and how tracks are drawn (odamot-overlay, odamot-view).
add_library(odamot_node_support STATIC src/compatibility.cpp src/conversions.cpp src/image_codec.cpp src/node_main.cpp src/stage_cpu.cpp
                                       src/stage_timing.cpp src/stationary_tracks.cpp src/track_drawing.cpp src/track_log.cpp)
add_library(odamot::node_support ALIAS odamot_node_support)
target_include_directories(odamot_node_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(odamot_node_support PUBLIC odamot::pipeline odamot::transport odamot::io opencv_imgcodecs opencv_imgproc)
odamot_target_defaults(odamot_node_support)

odamot_add_tests(node_support SOURCES tests/compatibility_test.cpp tests/conversions_test.cpp tests/image_codec_test.cpp
                  tests/stage_cpu_test.cpp tests/stationary_tracks_test.cpp tests/track_log_test.cpp LIBS odamot::node_support)
