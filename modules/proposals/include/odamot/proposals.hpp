#pragma once

// Object proposals (paper §3.1): Edge Boxes, BING, the fast profile's dense
// windows and the CNN profiles' head-decoded boxes, behind one
// ProposalGenerator interface.

#include "odamot/proposals/bing.hpp"
#include "odamot/proposals/dense_windows.hpp"
#include "odamot/proposals/edge_boxes.hpp"
#include "odamot/proposals/factory.hpp"
#include "odamot/proposals/gradient_edges.hpp"
#include "odamot/proposals/head_proposals.hpp"
#include "odamot/proposals/proposal.hpp"
