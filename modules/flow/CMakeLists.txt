odamot_add_module(flow
  PUBLIC_DEPS odamot::common opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_video opencv_optflow)
