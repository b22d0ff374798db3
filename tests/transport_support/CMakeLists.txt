# Shared by the multi-process transport tests: a port and channel prefix of
# each test process (odamot::process::ChildProcess starts the others) and a
# tiny node (odamot-test-echo-node) that ACKs every image it receives.
add_library(odamot_transport_test_support INTERFACE)
add_library(odamot::transport_test_support ALIAS odamot_transport_test_support)
target_include_directories(odamot_transport_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(odamot_transport_test_support INTERFACE odamot::process)

odamot_add_app(odamot-test-echo-node SOURCES echo_node.cpp LIBS odamot::transport)
target_compile_definitions(odamot_transport_test_support INTERFACE
  ODAMOT_ECHO_NODE_EXE="$<TARGET_FILE:odamot-test-echo-node>")
