if(ODAMOT_BUILD_BENCHMARKS)
  odamot_add_app(odamot-bench-eval SOURCES bench_eval.cpp LIBS odamot::eval benchmark::benchmark odamot::shared_data)
  target_compile_definitions(odamot-bench-eval PRIVATE
    ODAMOT_KITTI_SEQMAP="${CMAKE_SOURCE_DIR}/config/kitti/evaluate_tracking.seqmap.training")
endif()
