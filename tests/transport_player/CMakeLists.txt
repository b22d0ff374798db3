# odamot-player against a real ACK-ing node (odamot-test-echo-node) over udpm.
odamot_add_tests(transport_player
  SOURCES player_test.cpp
  LIBS odamot::transport odamot::transport_test_support opencv_imgcodecs
  TIMEOUT 60)
add_dependencies(test_transport_player odamot-test-echo-node odamot-player)
target_compile_definitions(test_transport_player PRIVATE ODAMOT_PLAYER_EXE="$<TARGET_FILE:odamot-player>")
