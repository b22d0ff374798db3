# The figures of odamot-eval --plot and odamot-log-results --timing --plot
# (scripts/plot_results.py, matplotlib in .venv): written, the right size,
# the same bytes twice, the tools' stdout untouched; latencies as logged.
if(TARGET odamot-eval AND TARGET odamot-log-results)
  add_test(NAME plots COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/plots_test.py
                              ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(plots PROPERTIES TIMEOUT 300)
endif()
