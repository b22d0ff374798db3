# Same input and profile => byte-identical result files, whatever the OpenCV
# thread count (docs/architecture.md, determinism contract).
add_test(NAME run_determinism
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_determinism.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR}/config/fast.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(run_determinism PROPERTIES TIMEOUT 600)
