# The vtest demo in lockstep (deterministic): the shipped CNN profile must not
# leave tracks standing on the background (ctest -L demo).
odamot_add_tests(demo
  SOURCES demo_test.cpp
  LIBS odamot::pipeline_runs_support odamot::node_support
  TIMEOUT 1800
  LABELS demo)
add_dependencies(test_demo odamot-launch odamot-features odamot-flow odamot-tracker odamot-learner odamot-player)
