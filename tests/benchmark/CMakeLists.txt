# odamot-benchmark on a synthetic KITTI sequence and the same frames as a
# MOTChallenge sequence: every record of benchmark.json holds what odamot-eval
# computes for its result file, the Markdown table shows those figures, and
# bad options exit 2.
add_test(NAME benchmark_records
  COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/benchmark_records.py
          --bin ${CMAKE_BINARY_DIR}/bin --config-dir ${CMAKE_SOURCE_DIR}/config
          --work ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(benchmark_records PROPERTIES TIMEOUT 900)
