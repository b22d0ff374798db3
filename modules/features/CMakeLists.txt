odamot_add_module(features
  PUBLIC_DEPS odamot::common Eigen3::Eigen opencv_core opencv_imgproc
  PRIVATE_DEPS opencv_dnn
  TEST_LIBS opencv_imgcodecs opencv_dnn opencv_videoio)
# The own convolution kernels add each output's products in a fixed order:
# no contraction into fused multiply-adds, so no result depends on the CPU.
set_source_files_properties(src/cnn_convolutions.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
if(TARGET test_features)
  # The kernels' tests compare with a plain loop over the same sums, contracted no more than the kernels.
  target_include_directories(test_features PRIVATE src)
  set_source_files_properties(tests/cnn_convolutions_test.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
endif()
