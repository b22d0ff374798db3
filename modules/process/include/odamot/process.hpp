#pragma once

// Umbrella header of odamot::process.
#include "odamot/process/child_process.hpp"
#include "odamot/process/output_pipe.hpp"
