# odamot-bench-perception: per-stage timings of the perception modules at
# 1242x375 on real KITTI frames, one OpenCV thread (docs/benchmarks.md).
# Stages of the proposals and detector modules are included when those
# modules are built.
if(ODAMOT_BUILD_BENCHMARKS)
  odamot_add_app(odamot-bench-perception SOURCES bench_perception.cpp
    LIBS odamot::features odamot::flow benchmark::benchmark opencv_imgcodecs opencv_imgproc odamot::shared_data)
  if(TARGET odamot_proposals)
    target_link_libraries(odamot-bench-perception PRIVATE odamot::proposals)
    target_compile_definitions(odamot-bench-perception PRIVATE ODAMOT_BENCH_PROPOSALS=1)
  endif()
  if(TARGET odamot_detector)
    target_link_libraries(odamot-bench-perception PRIVATE odamot::detector)
    target_compile_definitions(odamot-bench-perception PRIVATE ODAMOT_BENCH_DETECTOR=1)
  endif()
endif()
