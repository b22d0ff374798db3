if(ODAMOT_BUILD_BENCHMARKS)
  odamot_add_app(odamot-bench-fhog SOURCES bench_fhog.cpp
    LIBS odamot::features benchmark::benchmark opencv_imgcodecs odamot::shared_data)
endif()
