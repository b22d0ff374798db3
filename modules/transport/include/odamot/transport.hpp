#pragma once

// LCM glue: the node base every ODAMOT process uses (the only module that
// knows LCM, ARCHITECTURE §4).
#include "odamot/transport/channels.hpp"
#include "odamot/transport/frame_buffer.hpp"
#include "odamot/transport/frame_schedule.hpp"
#include "odamot/transport/frame_stage.hpp"
#include "odamot/transport/log_parts.hpp"
#include "odamot/transport/message_codec.hpp"
#include "odamot/transport/node.hpp"
#include "odamot/transport/shutdown.hpp"
#include "odamot/transport/transport_params.hpp"
#include "odamot/transport/validate.hpp"
