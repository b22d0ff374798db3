# Faults with real processes over udpm: garbage into a node, a required node
# killed mid-run under odamot-launch.
odamot_add_tests(faults
  SOURCES faults_test.cpp
  LIBS odamot::pipeline_runs_support
  TIMEOUT 180)
add_dependencies(test_faults odamot-launch odamot-features odamot-flow odamot-tracker odamot-learner odamot-player)
