# Same input and profile => byte-identical result files, whatever the OpenCV
# thread count and stage schedule (docs/architecture.md, determinism contract).
add_test(NAME run_determinism
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_determinism.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR}/config/fast.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(run_determinism PROPERTIES TIMEOUT 600)
# The same contract for the CNN profile (OpenCV DNN's forward pass with 1 and 2 threads).
add_test(NAME run_determinism_cnn
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_determinism_cnn.sh ${CMAKE_BINARY_DIR}/bin
          ${CMAKE_SOURCE_DIR}/config/pedestrian-coco.yaml ${CMAKE_CURRENT_BINARY_DIR}/work-cnn)
set_tests_properties(run_determinism_cnn PROPERTIES TIMEOUT 600)
