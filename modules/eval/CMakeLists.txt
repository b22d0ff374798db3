odamot_add_module(eval
  PUBLIC_DEPS odamot::common odamot::io
  PRIVATE_DEPS yaml-cpp)
