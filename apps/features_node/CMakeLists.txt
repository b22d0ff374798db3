# odamot-features: the proposals+features process (IMAGE -> FEATURES).
odamot_add_app(odamot-features SOURCES main.cpp LIBS odamot::node_support)
