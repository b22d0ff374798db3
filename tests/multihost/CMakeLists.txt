# Two hosts: two network namespaces joined by a veth pair, the set split
# between them over udpm with ttl=1 (config/launch/host-camera.yaml and
# host-tracking.yaml); its lockstep result equals a single-host run's byte for
# byte. Needs root (network namespaces); skips otherwise. ctest -L multihost.
odamot_add_tests(multihost
  SOURCES multihost_test.cpp
  LIBS odamot::pipeline_runs_support odamot::node_support
  TIMEOUT 300
  LABELS multihost)
add_dependencies(test_multihost odamot-launch odamot-features odamot-flow odamot-tracker odamot-learner odamot-player
                 odamot-log-results)
