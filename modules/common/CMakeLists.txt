odamot_add_module(common
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp)
# Rng's draws are platform-identical only without fused multiply-adds (GCC
# does not contract in ISO mode, but clang does by default).
set_source_files_properties(src/random.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# The pinned reference draws of tests/random_test.cpp against 50-digit arithmetic.
add_test(NAME rng_reference
  COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python ${CMAKE_SOURCE_DIR}/scripts/rng_reference.py
          --check ${CMAKE_CURRENT_SOURCE_DIR}/tests/random_test.cpp)
