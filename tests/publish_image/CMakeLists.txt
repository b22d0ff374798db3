# scripts/publish_image.py against a real features node over udpm: with
# --dedicated its images reach a node that has IMAGE on a bus of its own, and
# without it they do not.
if(TARGET odamot-features)
  add_test(NAME publish_image COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/publish_image_test.py
                                      ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(publish_image PROPERTIES TIMEOUT 120
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/lcmtypes/python")
endif()
