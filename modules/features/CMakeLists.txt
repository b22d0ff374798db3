odamot_add_module(features
  PUBLIC_DEPS odamot::common Eigen3::Eigen opencv_core opencv_imgproc
  PRIVATE_DEPS opencv_dnn
  TEST_LIBS opencv_imgcodecs opencv_dnn opencv_videoio)
