#pragma once

// The rules a sequence is scored by: the KITTI devkit's, or one of the
// MOTChallenge benchmarks' as TrackEval 1.3.0's MotChallenge2DBox applies them.

#include <string>
#include <vector>

namespace odamot::eval {

enum class Convention {
  Kitti,  // CLEAR MOT by the KITTI devkit; HOTA and IDF1 on TrackEval's Kitti2DBox preprocessing
  Mot15,  // TrackEval's MOT15: no class preprocessing; ground truth with conf 0 is not evaluated
  Mot16,  // TrackEval's MOT16 and MOT17: result boxes matched to a distractor are removed, only
          // pedestrians with a non-zero "consider" mark are evaluated
  Mot20   // TrackEval's MOT20: as MOT16, with non_mot_vehicle a distractor too
};

// "kitti", "mot15", "mot16" or "mot20".
std::string conventionName(Convention c);
// The reverse; "mot17" is "mot16" (the same rules). std::invalid_argument otherwise.
Convention conventionFromName(const std::string& name);

bool isMotChallenge(Convention c);

// MOTChallenge 16+ class ids (the ground truth's 8th column), TrackEval's names.
namespace mot_class {
constexpr int kPedestrian = 1;
constexpr int kPersonOnVehicle = 2;
constexpr int kNonMotVehicle = 6;
constexpr int kStaticPerson = 7;
constexpr int kDistractor = 8;
constexpr int kReflection = 12;
constexpr int kLargest = 13;  // crowd; 1 .. 13 are the valid classes
}  // namespace mot_class

// The classes whose matched result boxes TrackEval removes before scoring:
// person_on_vehicle, static_person, distractor and reflection; MOT20 adds
// non_mot_vehicle. Empty for Kitti and Mot15.
std::vector<int> motDistractorClasses(Convention c);

}  // namespace odamot::eval
