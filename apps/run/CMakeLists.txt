odamot_add_app(odamot-run
  SOURCES main.cpp
  LIBS odamot::pipeline odamot::io odamot::eval)
