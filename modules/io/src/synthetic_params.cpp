#include <stdexcept>

#include "odamot/common/config.hpp"
#include "odamot/io/synthetic.hpp"

namespace odamot::io {

SyntheticStyle SyntheticStyle::source() {
  SyntheticStyle s;
  s.name = "source";
  s.body_colors = {{40, 40, 200},   {170, 70, 30}, {40, 200, 230}, {225, 225, 225},
                   {175, 175, 170}, {35, 35, 35},  {50, 140, 40},  {30, 110, 220}};
  s.window_color = {90, 60, 40};
  s.tyre_color = {25, 25, 25};
  s.sky_top = {230, 170, 110};
  s.sky_horizon = {245, 225, 205};
  s.road_color = {105, 105, 110};
  s.building_color = {150, 175, 200};
  s.marking_color = {235, 240, 240};
  s.texture_wavelength = 12;
  s.texture_contrast = 0.12;
  s.object_texture_contrast = 0.06;
  s.gain = 1.0;
  s.gamma = 1.0;
  s.illumination_gradient = 0.0;
  s.tint = {1, 1, 1};
  s.blur_sigma = 0;
  s.noise_sigma = 2;
  return s;
}

SyntheticStyle SyntheticStyle::target() {
  SyntheticStyle s;
  s.name = "target";
  s.body_colors = {{95, 85, 45}, {110, 60, 95}, {70, 105, 100}, {175, 165, 195}, {95, 95, 90}, {130, 120, 70}};
  s.window_color = {120, 210, 240};  // lit from inside: bright, where the source's windows are dark
  s.tyre_color = {45, 40, 40};
  s.sky_top = {70, 40, 35};
  s.sky_horizon = {110, 130, 190};
  s.road_color = {85, 75, 70};
  s.building_color = {95, 80, 75};
  s.marking_color = {150, 170, 190};
  s.texture_wavelength = 48;
  s.texture_contrast = 0.35;
  s.object_texture_contrast = 0.2;
  s.gain = 0.8;
  s.gamma = 1.5;
  s.illumination_gradient = -0.6;
  s.tint = {1.15, 1.0, 0.85};
  // Moderate blur and noise: the source detector still finds some cars (as a
  // PASCAL detector does on KITTI), so adaptation has detections to start from.
  s.blur_sigma = 0.8;
  s.noise_sigma = 6;
  return s;
}

SyntheticStyle SyntheticStyle::named(const std::string& name) {
  if (name == "source") return source();
  if (name == "target") return target();
  throw std::invalid_argument("unknown synthetic style '" + name + "' (expected source or target)");
}

SyntheticSceneParams SyntheticSceneParams::fromConfig(const ConfigSection& section) {
  SyntheticSceneParams p;
  section.read("seed", p.seed, Range<int>{0, 2147483647});
  section.read("sequence", p.sequence, Range<int>{0, 9999});
  section.read("width", p.width, Range<int>{64, 8192});
  section.read("height", p.height, Range<int>{48, 8192});
  section.read("frames", p.frames, Range<int>{1, 100000});
  section.read("fps", p.fps, Range<double>{0.1, 1000.0});
  section.read("initial_objects", p.initial_objects, Range<int>{0, 100});
  section.read("max_objects", p.max_objects, Range<int>{0, 100});
  section.read("spawn_rate", p.spawn_rate, Range<double>{0.0, 100.0});
  section.read("min_speed", p.min_speed, Range<double>{0.0, 10000.0});
  section.read("max_speed", p.max_speed, Range<double>{0.0, 10000.0});
  section.read("depth_speed", p.depth_speed, Range<double>{0.0, 1000.0});
  section.read("height_scale", p.height_scale, Range<double>{0.05, 2.0});
  section.read("min_aspect", p.min_aspect, Range<double>{0.2, 10.0});
  section.read("max_aspect", p.max_aspect, Range<double>{0.2, 10.0});
  section.read("horizon", p.horizon, Range<double>{0.05, 0.9});
  section.read("far_bottom", p.far_bottom, Range<double>{0.05, 1.5});
  section.read("near_bottom", p.near_bottom, Range<double>{0.05, 1.5});
  section.read("pan_speed", p.pan_speed, Range<double>{-10000.0, 10000.0});
  section.read("zoom_rate", p.zoom_rate, Range<double>{0.0, 1.0});
  section.read("min_visible_fraction", p.min_visible_fraction, Range<double>{0.0, 1.0});
  section.read("threads", p.threads, Range<int>{1, 64});
  std::string style = p.style.name;
  section.read("style", style, {"source", "target"});
  p.style = SyntheticStyle::named(style);
  const ConfigSection appearance = section.section("appearance", true);
  SyntheticStyle& s = p.style;
  appearance.read("texture_wavelength", s.texture_wavelength, Range<double>{2.0, 1000.0});
  appearance.read("texture_contrast", s.texture_contrast, Range<double>{0.0, 1.0});
  appearance.read("object_texture_contrast", s.object_texture_contrast, Range<double>{0.0, 1.0});
  appearance.read("gain", s.gain, Range<double>{0.05, 5.0});
  appearance.read("gamma", s.gamma, Range<double>{0.2, 5.0});
  appearance.read("illumination_gradient", s.illumination_gradient, Range<double>{-1.5, 1.5});
  appearance.read("blur_sigma", s.blur_sigma, Range<double>{0.0, 20.0});
  appearance.read("noise_sigma", s.noise_sigma, Range<double>{0.0, 100.0});
  appearance.finish();
  section.finish();
  p.validate();
  return p;
}

void SyntheticSceneParams::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("synthetic scene: " + what); };
  if (width < 64 || height < 48) fail("the image must be at least 64x48");
  if (frames < 1) fail("frames must be >= 1");
  if (!(fps > 0)) fail("fps must be > 0");
  if (max_objects < initial_objects) fail("max_objects must be >= initial_objects");
  if (!(min_speed <= max_speed)) fail("min_speed must be <= max_speed");
  if (!(min_aspect <= max_aspect) || !(min_aspect > 0)) fail("need 0 < min_aspect <= max_aspect");
  if (!(horizon < far_bottom && far_bottom <= near_bottom)) fail("need horizon < far_bottom <= near_bottom");
  if (!(zoom_rate >= 0)) fail("zoom_rate must be >= 0 (the camera zooms in)");
  if (threads < 1) fail("threads must be >= 1");
  if (style.body_colors.empty()) fail("the style needs at least one body colour");
}

}  // namespace odamot::io
