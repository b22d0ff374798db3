# odamot-benchmark (./odamot benchmark): every mode of every profile on every
# real sequence, scored by the evaluator. Finding the sequences and writing the
# records and the table are a library of their own, tested without running the
# pipeline; tests/benchmark runs the tool on a synthetic sequence.
add_library(odamot_benchmark_support STATIC benchmark.cpp)
target_include_directories(odamot_benchmark_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(odamot_benchmark_support PUBLIC odamot::eval odamot::io)
odamot_target_defaults(odamot_benchmark_support)

odamot_add_app(odamot-benchmark SOURCES main.cpp
  LIBS odamot_benchmark_support odamot::pipeline odamot::io odamot::eval odamot_tool_support)
target_include_directories(odamot-benchmark PRIVATE ${CMAKE_SOURCE_DIR}/apps/run)

odamot_add_tests(benchmark_app SOURCES tests/benchmark_test.cpp LIBS odamot_benchmark_support)
