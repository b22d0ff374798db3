odamot_add_module(learning
  PUBLIC_DEPS odamot::common odamot::features Eigen3::Eigen)
