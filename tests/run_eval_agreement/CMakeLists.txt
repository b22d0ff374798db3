# odamot-run's evaluation JSON equals odamot-eval's on the same result and
# ground truth files, for KITTI and MOTChallenge sources, with and without
# --max-frames (one scoring path, eval::scoreResultFiles). TUD-Campus is added
# when ../shared has it.
add_test(NAME run_eval_agreement
  COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/run_eval_agreement.py
          --bin ${CMAKE_BINARY_DIR}/bin --config-dir ${CMAKE_SOURCE_DIR}/config --shared ${ODAMOT_SHARED_DIR}
          --work ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(run_eval_agreement PROPERTIES TIMEOUT 900)
