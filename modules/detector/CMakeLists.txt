odamot_add_module(detector
  PUBLIC_DEPS odamot::common odamot::features Eigen3::Eigen
  TEST_LIBS odamot::io)
