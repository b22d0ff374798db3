odamot_add_module(features
  PUBLIC_DEPS odamot::common Eigen3::Eigen opencv_core opencv_imgproc
  TEST_LIBS opencv_imgcodecs)
