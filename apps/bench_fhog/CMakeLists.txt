if(ODAMOT_BUILD_BENCHMARKS)
  odamot_add_app(odamot-bench-fhog SOURCES bench_fhog.cpp
    LIBS odamot::features benchmark::benchmark opencv_imgcodecs)
  target_compile_definitions(odamot-bench-fhog PRIVATE ODAMOT_SHARED_DIR="${ODAMOT_SHARED_DIR}")
endif()
