#pragma once

// Umbrella header of odamot::io.
#include "odamot/io/encoded_image.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/io/mot_format.hpp"
#include "odamot/io/sequence_source.hpp"
#include "odamot/io/synthetic.hpp"
