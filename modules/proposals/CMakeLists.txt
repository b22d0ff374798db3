odamot_add_module(proposals
  PUBLIC_DEPS odamot::common odamot::features opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_ximgproc opencv_saliency
  TEST_LIBS odamot::io opencv_dnn opencv_videoio)
