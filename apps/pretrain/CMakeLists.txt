# odamot-pretrain: offline detector training (logistic regression with
# hard-negative mining), DPM import with Platt calibration, and detector AP.
# The training core is a library so that tests/training_test.cpp runs it.
add_library(odamot_pretrain_core STATIC training.cpp datasets.cpp)
target_include_directories(odamot_pretrain_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(odamot_pretrain_core PUBLIC odamot::detector odamot::features odamot::io opencv_imgcodecs
                      opencv_imgproc)
odamot_target_defaults(odamot_pretrain_core)
odamot_add_app(odamot-pretrain SOURCES main.cpp profile_commands.cpp LIBS odamot_pretrain_core odamot::pipeline
               opencv_videoio)
odamot_add_tests(pretrain SOURCES tests/training_test.cpp LIBS odamot_pretrain_core TIMEOUT 120)
