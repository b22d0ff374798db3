# odamot-bench-cnn: what the ConvNet profile's features stage costs per frame
# (the network alone, and the whole stage with head proposals and int16
# quantisation), at KITTI size and 640x480, with 1 and 2 OpenCV threads, and
# its FEATURES and MODELS message sizes (docs/benchmarks.md).
if(ODAMOT_BUILD_BENCHMARKS)
  odamot_add_app(odamot-bench-cnn SOURCES bench_cnn.cpp
    LIBS odamot::pipeline odamot::node_support benchmark::benchmark opencv_imgcodecs odamot::shared_data)
  target_compile_definitions(odamot-bench-cnn PRIVATE ODAMOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
