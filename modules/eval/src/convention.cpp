#include "odamot/eval/convention.hpp"

#include <stdexcept>

namespace odamot::eval {

std::string conventionName(Convention c) {
  switch (c) {
    case Convention::Kitti:
      return "kitti";
    case Convention::Mot15:
      return "mot15";
    case Convention::Mot16:
      return "mot16";
    case Convention::Mot20:
      return "mot20";
  }
  return "?";
}

Convention conventionFromName(const std::string& name) {
  if (name == "kitti") return Convention::Kitti;
  if (name == "mot15") return Convention::Mot15;
  if (name == "mot16" || name == "mot17") return Convention::Mot16;
  if (name == "mot20") return Convention::Mot20;
  throw std::invalid_argument("unknown convention '" + name + "': expected kitti, mot15, mot16, mot17 or mot20");
}

bool isMotChallenge(Convention c) { return c != Convention::Kitti; }

std::vector<int> motDistractorClasses(Convention c) {
  using namespace mot_class;
  if (c == Convention::Mot16) return {kPersonOnVehicle, kStaticPerson, kDistractor, kReflection};
  if (c == Convention::Mot20) return {kPersonOnVehicle, kNonMotVehicle, kStaticPerson, kDistractor, kReflection};
  return {};
}

}  // namespace odamot::eval
