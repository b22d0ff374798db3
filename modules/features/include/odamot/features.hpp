#pragma once

// Umbrella header of the features module: dense feature maps and window pooling.
#include "odamot/features/cnn.hpp"
#include "odamot/features/darknet.hpp"
#include "odamot/features/dense_scoring.hpp"
#include "odamot/features/extractor.hpp"
#include "odamot/features/feature_map.hpp"
#include "odamot/features/fhog.hpp"
#include "odamot/features/minifv.hpp"
#include "odamot/features/minifv_descriptors.hpp"
#include "odamot/features/minifv_model.hpp"
#include "odamot/features/quantization.hpp"
