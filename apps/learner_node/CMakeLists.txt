# odamot-learner: the learner process (FEATURES, SAMPLES -> MODELS).
odamot_add_app(odamot-learner SOURCES main.cpp LIBS odamot::node_support)
