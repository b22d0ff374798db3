# odamot-eval against TrackEval (installed in .venv by scripts/setup.sh) on
# TUD-Campus and the KITTI tracker outputs: HOTA, DetA, AssA and IDF1 to 1e-4.
# Skips (exit 77) without ../shared.
if(TARGET odamot-eval)
  add_test(NAME eval_trackeval_crosscheck
    COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/trackeval_crosscheck.py
            $<TARGET_FILE:odamot-eval> ${ODAMOT_SHARED_DIR}
            ${CMAKE_SOURCE_DIR}/config/kitti/evaluate_tracking.seqmap.training)
  set_tests_properties(eval_trackeval_crosscheck PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
