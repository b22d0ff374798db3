#pragma once

// Umbrella header of odamot::common.
#include "odamot/common/assignment.hpp"
#include "odamot/common/box.hpp"
#include "odamot/common/checkpoint.hpp"
#include "odamot/common/command_line.hpp"
#include "odamot/common/config.hpp"
#include "odamot/common/error.hpp"
#include "odamot/common/fingerprint.hpp"
#include "odamot/common/header.hpp"
#include "odamot/common/json_text.hpp"
#include "odamot/common/random.hpp"
#include "odamot/common/sha256.hpp"
