# odamot-flow: the optical flow process (IMAGE -> FLOW).
odamot_add_app(odamot-flow SOURCES main.cpp LIBS odamot::node_support)
