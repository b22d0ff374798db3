odamot_add_app(odamot-synth SOURCES main.cpp LIBS odamot::io)
