# ./odamot bench-set end to end on the first frames of KITTI 0017 (fast profile):
# every figure of the JSON is there and consistent, the lockstep set's result is
# byte-identical to odamot-run's, the table names each target. Timings are not
# judged here (docs/benchmarks.md). Skips (77) without ../shared.
if(TARGET odamot-run AND TARGET odamot-launch AND TARGET odamot-log-results)
  add_test(NAME bench_set COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/bench_set_test.py
                                  ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(bench_set PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS "bench_set")
endif()
