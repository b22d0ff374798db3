#pragma once

// Umbrella header of odamot::learning: on-line multi-task learning of the
// target models and the category adapter (paper §3.2-3.3).
#include "odamot/learning/multi_task_learner.hpp"
