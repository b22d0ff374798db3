# Restart and resume (ctest -L resume): a node SIGKILLed at seeded random
# frames of a lockstep run is restarted by odamot-launch (restart: on-failure)
# and resumes; the run completes with the uninterrupted run's result file
# byte for byte.
odamot_add_tests(resume
  SOURCES resume_test.cpp
  LIBS odamot::pipeline_runs_support odamot::node_support
  TIMEOUT 600
  LABELS resume)
add_dependencies(test_resume odamot-launch odamot-features odamot-flow odamot-tracker odamot-learner odamot-player
                 odamot-log-results)
