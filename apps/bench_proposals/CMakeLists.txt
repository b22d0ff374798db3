if(ODAMOT_BUILD_BENCHMARKS)
  odamot_add_app(odamot-bench-proposals SOURCES bench_proposals.cpp
    LIBS odamot::proposals odamot::detector benchmark::benchmark opencv_imgcodecs opencv_ximgproc
         odamot::shared_data)
endif()
