#pragma once

// Umbrella header of odamot::pipeline: the process graph's stages as plain
// C++ (no LCM), shared by the LCM nodes and the single-process runner.
#include "odamot/pipeline/frames.hpp"
#include "odamot/pipeline/params.hpp"
#include "odamot/pipeline/results.hpp"
#include "odamot/pipeline/in_memory_pipeline.hpp"
#include "odamot/pipeline/stages.hpp"
