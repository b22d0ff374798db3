# odamot-pretrain: offline detector training (logistic regression with
# hard-negative mining), DPM import with Platt calibration, and detector AP.
odamot_add_app(odamot-pretrain SOURCES main.cpp datasets.cpp
  LIBS odamot::detector odamot::features odamot::io opencv_imgcodecs opencv_imgproc)
