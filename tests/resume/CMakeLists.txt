# Restart and resume (ctest -L resume): a node SIGKILLed at seeded random
# frames of a lockstep run is restarted by odamot-launch (restart: on-failure)
# and resumes; the run completes with the uninterrupted run's result file
# byte for byte.
odamot_add_tests(resume
  SOURCES resume_test.cpp
  LIBS odamot::pipeline_runs_support odamot::node_support
  # About 2 x 100 s per test on a quiet 2-core machine; the margin is for a
  # loaded one (KITTI 0017 ran at 0.2 frames/s under load average 15).
  TIMEOUT 1500
  LABELS resume)
add_dependencies(test_resume odamot-launch odamot-features odamot-flow odamot-tracker odamot-learner odamot-player
                 odamot-log-results)
