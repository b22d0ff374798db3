# The paper's claim on synthetic data with exact labels: a car detector
# pre-trained on the source style, tracking on 5 target-style seeds; mean MOTA
# must order ODAMOT > CIT > CFT and ODAMOT >= SORT. The margins are printed.
add_test(NAME synthetic_ordering
  COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python ${CMAKE_SOURCE_DIR}/scripts/synthetic_experiment.py
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/work --frames 60 --check)
set_tests_properties(synthetic_ordering PROPERTIES TIMEOUT 1500)
