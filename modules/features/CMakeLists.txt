odamot_add_module(features
  PUBLIC_DEPS odamot::common Eigen3::Eigen opencv_core opencv_imgproc
  PRIVATE_DEPS opencv_dnn
  TEST_LIBS opencv_imgcodecs opencv_dnn opencv_videoio)
# The own convolution kernels add each output's products in a fixed order, by
# explicit fused multiply-adds only: no other contraction, so no result depends
# on the CPU. Their 64-byte vectors pass between inlined functions only, so the
# ABI note for such vectors without AVX-512 (-Wpsabi) does not apply.
set_source_files_properties(src/cnn_convolutions.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
if(TARGET test_features)
  # The kernels' tests compare with a plain loop over the same sums, contracted no more than the kernels.
  target_include_directories(test_features PRIVATE src)
  set_source_files_properties(tests/cnn_convolutions_test.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
endif()
