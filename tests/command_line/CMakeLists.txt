# Every odamot-* executable of bin/: --help (exit 0, every option with its
# default), an unknown option and a missing value (exit 2, naming the option).
add_test(NAME command_line COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/command_line_test.py
                                   ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(command_line PROPERTIES TIMEOUT 600)
