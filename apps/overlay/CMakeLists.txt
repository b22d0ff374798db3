# odamot-overlay: a recorded run's tracks drawn on its input video, plus a summary.
odamot_add_app(odamot-overlay SOURCES main.cpp LIBS odamot::node_support opencv_videoio)
