odamot_add_module(learning
  PUBLIC_DEPS odamot::common odamot::detector Eigen3::Eigen)
