# odamot-tracker: the tracker process (FEATURES, FLOW, MODELS -> TRACKS, SAMPLES).
odamot_add_app(odamot-tracker SOURCES main.cpp LIBS odamot::node_support)
