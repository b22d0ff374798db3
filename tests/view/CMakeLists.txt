# odamot-view under Xvfb: its window on an X display (xwd screenshot) shows
# boxes where the TRACKS published over real udpm put them; --headless and a
# recorded log too.
if(TARGET odamot-view)
  add_test(NAME view_xvfb COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/view_test.py
                                  ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(view_xvfb PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/lcmtypes/python")
endif()
