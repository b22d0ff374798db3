# odamot-view (./odamot view): live tracks from LCM, or a recorded run over its
# frames, in a window (OpenCV highgui) or written as PNG / MJPEG (--headless).
add_library(odamot_viewer STATIC viewer.cpp)
target_include_directories(odamot_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(odamot_viewer PUBLIC odamot::node_support opencv_imgproc)
odamot_target_defaults(odamot_viewer)

odamot_add_app(odamot-view SOURCES main.cpp LIBS odamot_viewer opencv_highgui opencv_videoio)

odamot_add_tests(viewer SOURCES tests/viewer_test.cpp LIBS odamot_viewer)
