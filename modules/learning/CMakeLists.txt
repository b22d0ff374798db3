odamot_add_module(learning
  PUBLIC_DEPS odamot::common odamot::features odamot::detector Eigen3::Eigen)
