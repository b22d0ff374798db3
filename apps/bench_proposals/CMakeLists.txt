if(ODAMOT_BUILD_BENCHMARKS)
  odamot_add_app(odamot-bench-proposals SOURCES bench_proposals.cpp
    LIBS odamot::proposals odamot::detector benchmark::benchmark opencv_imgcodecs opencv_ximgproc)
  get_filename_component(_bench_proposals_shared "${ODAMOT_SHARED_DIR}" ABSOLUTE)
  target_compile_definitions(odamot-bench-proposals PRIVATE ODAMOT_SHARED_DIR="${_bench_proposals_shared}")
endif()
