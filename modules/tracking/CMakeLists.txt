odamot_add_module(tracking
  PUBLIC_DEPS odamot::common odamot::features odamot::flow odamot::detector
  TEST_LIBS odamot::proposals opencv_dnn opencv_videoio)
