# Fuzz targets (docs/operations.md, "Fuzzing"). Each fuzz/<name>_fuzzer.cpp
# defines LLVMFuzzerTestOneInput over one parser or decoder.
# - With ODAMOT_FUZZ (clang, its own build tree: ./odamot fuzz) they link
#   libFuzzer as odamot-fuzz-<name>, with odamot-fuzz-seeds beside them.
# - In a regular build they link replay_main.cpp as fuzz-replay-<name>, and
#   the inputs kept under fuzz/corpus/<name>/ (every crash found, fixed) are
#   the tests fuzz_corpus_<name>; fuzz_seeds replays freshly made seeds.
set(ODAMOT_FUZZ_TARGETS lcm_messages image_payload kitti_files mot_files yaml_profiles model_file dpm_xml darknet_model
    checkpoint)
set(fuzz_libs_lcm_messages odamot::node_support odamot::transport)
set(fuzz_libs_image_payload odamot::node_support odamot::transport)
set(fuzz_libs_kitti_files odamot::io)
set(fuzz_libs_mot_files odamot::io)
set(fuzz_libs_yaml_profiles odamot::pipeline odamot::transport odamot_launch)
set(fuzz_libs_model_file odamot::detector)
set(fuzz_libs_dpm_xml odamot::detector)
set(fuzz_libs_darknet_model odamot::features)
set(fuzz_libs_checkpoint odamot::common odamot::detector odamot::learning odamot::tracking odamot::transport)

if(ODAMOT_FUZZ)
  add_custom_target(odamot-fuzzers)
  foreach(name ${ODAMOT_FUZZ_TARGETS})
    odamot_add_app(odamot-fuzz-${name} SOURCES ${name}_fuzzer.cpp LIBS ${fuzz_libs_${name}})
    target_link_options(odamot-fuzz-${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(odamot-fuzzers odamot-fuzz-${name})
  endforeach()
  odamot_add_app(odamot-fuzz-seeds SOURCES seeds_main.cpp LIBS odamot::node_support odamot::pipeline)
  add_dependencies(odamot-fuzzers odamot-fuzz-seeds)
elseif(ODAMOT_BUILD_TESTS)
  foreach(name ${ODAMOT_FUZZ_TARGETS})
    odamot_add_app(fuzz-replay-${name} SOURCES ${name}_fuzzer.cpp replay_main.cpp LIBS ${fuzz_libs_${name}})
    file(GLOB kept CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}/*)
    if(kept)
      add_test(NAME fuzz_corpus_${name} COMMAND fuzz-replay-${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
      set_tests_properties(fuzz_corpus_${name} PROPERTIES TIMEOUT 120 LABELS fuzz)
    endif()
  endforeach()
  odamot_add_app(odamot-fuzz-seeds SOURCES seeds_main.cpp LIBS odamot::node_support odamot::pipeline)
  add_test(NAME fuzz_seeds
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replay_seeds.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/seeds
            ${CMAKE_SOURCE_DIR}/config/fast.yaml ${ODAMOT_FUZZ_TARGETS})
  set_tests_properties(fuzz_seeds PROPERTIES TIMEOUT 300 LABELS fuzz)
endif()
