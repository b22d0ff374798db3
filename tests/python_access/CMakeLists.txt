# Python access to a live run: scripts/examples/print_tracks.py (import odamot,
# .venv) subscribed to the TRACKS of a real process set over udpm prints what
# the tracker published, as lcm-logger recorded it.
odamot_add_tests(python_access
  SOURCES print_tracks_test.cpp
  LIBS odamot::pipeline_runs_support odamot::node_support
  TIMEOUT 300)
if(TARGET test_python_access)
  add_dependencies(test_python_access odamot-launch odamot-features odamot-flow odamot-tracker odamot-learner
                   odamot-player odamot_lcmtypes_gen)
endif()
