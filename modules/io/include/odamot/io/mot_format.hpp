#pragma once

// MOTChallenge text files: gt/gt.txt, det/det.txt and tracker results, one box
// per line as comma-separated `frame,id,x,y,w,h,conf[,...]`, and seqinfo.ini.

#include <optional>
#include <string>
#include <vector>

#include "odamot/common/box.hpp"

namespace odamot::io {

// One row of a MOTChallenge file.
struct MotObject {
  int frame = 1;          // 1-based frame number, as in the file
  int id = -1;            // track id; -1 for detections
  Box box;                // top-left x, y and w, h in pixels (image origin at (1, 1) in MOT files, kept as is)
  double confidence = 1;  // detection score; in gt, 1 = evaluate, 0 = ignore
  // Columns 8 onwards as read: world x, y, z (-1 when unknown) in MOT15 and
  // det files; class id and visibility in MOT16+ ground truth.
  std::vector<double> extra;

  bool operator==(const MotObject& o) const {
    return frame == o.frame && id == o.id && box == o.box && confidence == o.confidence && extra == o.extra;
  }
  bool operator!=(const MotObject& o) const { return !(*this == o); }
};

// Every row, in file order (blank lines skipped). Rows have 7 to 10 fields.
// Throws InputError naming file:line and the field for a missing file, a
// wrong field count, a non-numeric or non-finite value, a frame < 1, or a
// negative width or height.
std::vector<MotObject> readMotFile(const std::string& path);

// Writes a result file, one row `frame,id,x,y,w,h,conf,-1,-1,-1` per object
// (boxes with 3 decimals, confidence with 6), in the given order. Creates
// missing parent folders. Throws std::invalid_argument for a frame < 1, a
// non-finite value or the same (frame, id) twice, and InputError when the
// file cannot be written.
void writeMotResults(const std::string& path, const std::vector<MotObject>& rows);

// The [Sequence] section of a MOTChallenge seqinfo.ini.
struct MotSequenceInfo {
  std::string name;
  std::string image_dir = "img1";
  double frame_rate = 0;  // frames per second
  int length = 0;         // number of frames
  int width = 0, height = 0;
  std::string image_ext = ".jpg";
};

// Reads seqinfo.ini. name, frameRate, seqLength, imWidth and imHeight are
// required; imDir and imExt keep their defaults when absent; other keys are
// ignored. Throws InputError naming file:line and the key.
MotSequenceInfo readMotSequenceInfo(const std::string& path);

}  // namespace odamot::io
