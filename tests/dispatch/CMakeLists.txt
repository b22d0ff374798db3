# ./odamot's dispatch: stdout belongs to the tool (files and pipes), setup output
# goes to stderr, hyphenated commands resolve before they are built.
if(TARGET odamot-eval)
  add_test(NAME odamot_dispatch COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dispatch_test.sh ${CMAKE_SOURCE_DIR}
                                        ${CMAKE_BINARY_DIR})
  set_tests_properties(odamot_dispatch PROPERTIES TIMEOUT 300)
endif()
