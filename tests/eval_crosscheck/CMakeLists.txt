# odamot-eval against TrackEval 1.3.0 (installed in .venv by scripts/setup.sh):
# HOTA, DetA, AssA, IDF1 and, in the MOTChallenge conventions, CLEAR MOT and the
# counts, to 1e-4. The synthetic MOT17/MOT20 case needs nothing else; the real
# data (TUD-Campus, KITTI tracker outputs) skips (exit 77) without ../shared.
if(TARGET odamot-eval)
  add_test(NAME eval_trackeval_crosscheck
    COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/trackeval_crosscheck.py
            shared $<TARGET_FILE:odamot-eval> ${ODAMOT_SHARED_DIR}
            ${CMAKE_SOURCE_DIR}/config/kitti/evaluate_tracking.seqmap.training)
  set_tests_properties(eval_trackeval_crosscheck PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  add_test(NAME eval_trackeval_crosscheck_mot17_synthetic
    COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/trackeval_crosscheck.py
            synthetic $<TARGET_FILE:odamot-eval>)
  set_tests_properties(eval_trackeval_crosscheck_mot17_synthetic PROPERTIES TIMEOUT 300)
endif()
