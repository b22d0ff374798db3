# The real process set over real udpm (odamot-launch): deterministic lockstep
# replay, equivalence with odamot-run, lcm-logplayer compatibility, real rate.
add_library(odamot_pipeline_runs_support INTERFACE)
add_library(odamot::pipeline_runs_support ALIAS odamot_pipeline_runs_support)
target_include_directories(odamot_pipeline_runs_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(odamot_pipeline_runs_support INTERFACE odamot::transport_test_support odamot::io
                      odamot::features odamot::detector odamot::transport odamot::test_support)
target_compile_definitions(odamot_pipeline_runs_support INTERFACE
  ODAMOT_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
set(ODAMOT_PIPELINE_EXES odamot-launch odamot-features odamot-flow odamot-tracker odamot-learner odamot-player
    odamot-run odamot-log-results)

odamot_add_tests(replay
  SOURCES replay_test.cpp
  LIBS odamot::pipeline_runs_support odamot::node_support
  TIMEOUT 300)
add_dependencies(test_replay ${ODAMOT_PIPELINE_EXES})
