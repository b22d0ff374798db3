odamot_add_module(io
  PUBLIC_DEPS odamot::common ${OpenCV_LIBS}
  PRIVATE_DEPS Threads::Threads ZLIB::ZLIB)
