#pragma once

// The evaluator: KITTI devkit CLEAR MOT, MOTChallenge (MOT15, MOT16/17, MOT20) CLEAR MOT, HOTA and IDF1.
#include "odamot/eval/clear_mot.hpp"
#include "odamot/eval/convention.hpp"
#include "odamot/eval/dataset.hpp"
#include "odamot/eval/evaluation.hpp"
#include "odamot/eval/hota.hpp"
#include "odamot/eval/kitti.hpp"
#include "odamot/eval/match_frames.hpp"
#include "odamot/eval/mot.hpp"
#include "odamot/eval/report.hpp"
#include "odamot/eval/result_files.hpp"
#include "odamot/eval/sequence.hpp"
