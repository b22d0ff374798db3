odamot_add_app(odamot-proposal-recall
  SOURCES main.cpp
  LIBS odamot::proposals odamot::detector odamot::io opencv_imgcodecs)
get_filename_component(_proposal_recall_shared "${ODAMOT_SHARED_DIR}" ABSOLUTE)
target_compile_definitions(odamot-proposal-recall PRIVATE
  ODAMOT_PROPOSALS_DEFAULT_SHARED="${_proposal_recall_shared}")
target_compile_definitions(odamot-proposal-recall PRIVATE ODAMOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
