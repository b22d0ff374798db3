#pragma once

// KITTI tracking label and result files (devkit `label_02/SSSS.txt` format):
//   frame id type truncated occluded alpha x1 y1 x2 y2 h w l X Y Z ry [score]
// one object per line, fields separated by spaces.

#include <optional>
#include <string>
#include <vector>

#include "odamot/common/box.hpp"

namespace odamot::io {

// The 3-D part of a KITTI row, in camera coordinates (metres, radians). The
// defaults are KITTI's "unknown" values, which 2-D trackers write.
struct KittiBox3d {
  double height = -1, width = -1, length = -1;  // h w l
  double x = -1000, y = -1000, z = -1000;       // X Y Z of the bottom centre
  double rotation_y = -10;                      // ry
};

// One row of a KITTI tracking file.
struct KittiObject {
  int frame = 0;          // 0-based frame index
  int id = -1;            // track id; -1 for DontCare regions
  std::string type;       // "Car", "Pedestrian", "DontCare", ... (no blanks)
  double truncated = -1;  // tracking labels: level 0, 1, 2 (more of the object outside); -1 unknown
  int occluded = -1;      // 0 visible, 1 partly, 2 largely occluded, 3 unknown; -1 unknown
  double alpha = -10;     // observation angle, radians; -10 unknown
  Box box;                // 2-D box in pixels, from x1 y1 x2 y2
  KittiBox3d box3d;
  std::optional<double> score;  // the 18th column, in result files only

  bool operator==(const KittiObject& o) const;
  bool operator!=(const KittiObject& o) const { return !(*this == o); }
};

// Every row of a label or result file, in file order (blank lines are
// skipped; no filtering by type or id). Rows have 17 or 18 fields. Throws
// InputError naming file:line and the field for a missing file, a wrong field
// count, a non-numeric, non-integral or non-finite value, or x2 < x1 / y2 < y1.
std::vector<KittiObject> readKittiFile(const std::string& path);

// Writes ground truth rows (17 columns, the score is not written).
void writeKittiLabels(const std::string& path, const std::vector<KittiObject>& rows);

// Writes a result file in the devkit's 18-column format: numbers as fixed
// point with 6 decimals, single spaces, '\n' line ends, rows in the given
// order. Creates missing parent folders. Throws std::invalid_argument for rows
// the devkit would reject or misread (no score, a type with blanks, a
// non-finite value, the same (frame, id) twice), and InputError when the file
// cannot be written.
void writeKittiResults(const std::string& path, const std::vector<KittiObject>& rows);

// One row as written by writeKittiResults (with_score) or writeKittiLabels.
std::string formatKittiRow(const KittiObject& row, bool with_score);

}  // namespace odamot::io
