# Two real processes over real udpm: this test binary and odamot-test-echo-node.
odamot_add_tests(transport_udpm
  SOURCES udpm_test.cpp
  LIBS odamot::transport odamot::transport_test_support
  TIMEOUT 60)
add_dependencies(test_transport_udpm odamot-test-echo-node)
