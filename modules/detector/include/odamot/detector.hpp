#pragma once

// Umbrella header of the detector module: linear models, batched scoring,
// DPM import, our model file, sliding-window detection, calibration and AP.
#include "odamot/detector/average_precision.hpp"
#include "odamot/detector/calibration.hpp"
#include "odamot/detector/dpm_import.hpp"
#include "odamot/detector/head_import.hpp"
#include "odamot/detector/linear_model.hpp"
#include "odamot/detector/logistic_regression.hpp"
#include "odamot/detector/model_file.hpp"
#include "odamot/detector/scoring.hpp"
#include "odamot/detector/sliding_window.hpp"
