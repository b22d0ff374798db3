# odamot-log-results: a recorded run's TRACKS as a KITTI result file.
odamot_add_app(odamot-log-results SOURCES main.cpp LIBS odamot::node_support odamot_tool_support)
