odamot_add_module(detector
  PUBLIC_DEPS odamot::common odamot::features Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp
  TEST_LIBS odamot::io opencv_imgcodecs opencv_dnn opencv_videoio)
