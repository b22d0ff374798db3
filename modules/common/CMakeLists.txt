odamot_add_module(common
  SOURCES src/assignment.cpp src/box.cpp src/config.cpp src/error.cpp src/header.cpp src/random.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp)

odamot_add_tests(common
  SOURCES tests/assignment_test.cpp tests/box_test.cpp tests/config_test.cpp tests/random_test.cpp
  LIBS odamot::common)
