#pragma once

// Umbrella header of odamot::flow: dense optical flow (DeepFlow, DIS), the
// robust target velocity, and the flow_t message content.
#include "odamot/flow/flow_field.hpp"
#include "odamot/flow/median_flow.hpp"
#include "odamot/flow/optical_flow.hpp"
#include "odamot/flow/quantized_flow.hpp"
