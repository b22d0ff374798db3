#pragma once

// A synthetic KITTI-format sequence generator with exact ground truth and a
// controllable domain shift: side-view cars (one category, one consistent part
// structure: body, cabin, windows, two wheels) drive across a textured street
// seen by a panning and zooming camera. Two named appearance styles, "source"
// and "target", render the same geometry with different palettes, textures,
// illumination, blur and noise.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "odamot/common/box.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/io/sequence_source.hpp"

namespace odamot {
class ConfigSection;
}

namespace odamot::io {

// The appearance of one domain. Geometry never depends on it, so a source and
// a target sequence with the same seed have identical labels.
struct SyntheticStyle {
  std::string name;
  // Car body colours (BGR); each car draws one and jitters it.
  std::vector<cv::Vec3b> body_colors;
  cv::Vec3b window_color, tyre_color, sky_top, sky_horizon, road_color, building_color, marking_color;
  // Background texture: wavelength of its coarsest octave (px) and its relative contrast.
  double texture_wavelength = 24;
  double texture_contrast = 0.15;
  // Relative contrast of the texture on car bodies.
  double object_texture_contrast = 0.08;
  // Illumination: global gain, gamma (> 1 darkens mid-tones), and the gain
  // change from the left to the right edge of the image.
  double gain = 1.0;
  double gamma = 1.0;
  double illumination_gradient = 0.0;
  // Per-channel colour cast (BGR multipliers).
  cv::Vec3d tint{1, 1, 1};
  // Gaussian blur sigma (px, 0 = none) and additive Gaussian sensor noise (grey levels).
  double blur_sigma = 0;
  double noise_sigma = 2;

  // Sunny daylight, saturated colours, fine texture, sharp, little noise.
  static SyntheticStyle source();
  // Dusk and haze: muted bluish palette, lit windows, coarse blotchy texture,
  // dark uneven light, blur and strong noise.
  static SyntheticStyle target();
  // "source" or "target"; std::invalid_argument otherwise.
  static SyntheticStyle named(const std::string& name);
};

// Everything that defines a synthetic sequence (YAML section `synth`).
struct SyntheticSceneParams {
  // Seed of every random draw (geometry and appearance).
  int seed = 1;
  // The KITTI sequence number: image_02/SSSS and label_02/SSSS.txt.
  int sequence = 0;
  int width = 1242;
  int height = 375;
  int frames = 100;
  // Frames per second; speeds below are per second, so the rate only changes the sampling.
  double fps = 10;
  // Cars in view at frame 0, and at most this many in the scene at once.
  int initial_objects = 3;
  int max_objects = 8;
  // Expected new cars per second, entering from the image edges.
  double spawn_rate = 0.8;
  // Car speed along the street (px/s at the bottom of the image; farther cars move slower).
  double min_speed = 40;
  double max_speed = 160;
  // Largest speed towards or away from the camera (px/s of the car's bottom edge); the
  // resulting change of depth changes the car's scale.
  double depth_speed = 8;
  // Car height = height_scale * (bottom - horizon) px, with a per-car aspect (width / height).
  double height_scale = 0.55;
  double min_aspect = 2.1;
  double max_aspect = 2.7;
  // Horizon row, and the range of car bottoms, as fractions of the image height.
  double horizon = 0.42;
  double far_bottom = 0.62;
  double near_bottom = 1.04;
  // Camera pan (px/s, positive pans right) and zoom rate (relative zoom-in per second,
  // about the centre of the horizon).
  double pan_speed = 25;
  double zoom_rate = 0.02;
  // A car is labelled only when at least this fraction of its own pixels is visible
  // (inside the image and not hidden by nearer cars).
  double min_visible_fraction = 0.1;
  // The appearance; `style: source|target` in YAML picks a preset, and the
  // optional `appearance` mapping overrides its numeric fields.
  SyntheticStyle style = SyntheticStyle::source();
  // Threads that render and write frames in generateSyntheticSequence; the
  // output does not depend on it.
  int threads = 2;

  static SyntheticSceneParams fromConfig(const ConfigSection& section);
  // std::invalid_argument naming the first inconsistent value.
  void validate() const;
};

// One car in one frame.
struct SyntheticObject {
  int id = 0;
  Box full_box;             // the whole car in image pixels (integer corners), maybe outside the image
  int pixels = 0;           // pixels of its silhouette
  int pixels_in_image = 0;  // ... inside the image
  int pixels_visible = 0;   // ... inside the image and not covered by a nearer car
  bool labelled = false;    // visible enough to be in the ground truth
  KittiObject label;        // its ground-truth row (when labelled)
};

// One rendered frame.
struct SyntheticFrame {
  int index = 0;
  cv::Mat image;                         // 8-bit BGR
  cv::Mat object_index;                  // CV_16U: 0 background, k + 1 where objects[k] is the visible surface
  std::vector<SyntheticObject> objects;  // every car in the scene, farthest first
  std::vector<KittiObject> labels() const;
};

// Simulates the whole scene at construction (cheap), then renders any frame on demand.
class SyntheticScene {
 public:
  explicit SyntheticScene(const SyntheticSceneParams& params);
  ~SyntheticScene();
  SyntheticScene(SyntheticScene&&) noexcept;
  SyntheticScene& operator=(SyntheticScene&&) noexcept;

  const SyntheticSceneParams& params() const;
  int frameCount() const;
  // Deterministic: the same params give the same pixels and labels.
  SyntheticFrame render(int frame) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The scene as a sequence source, rendered on demand without files: the same
// frames, at params.fps, as the PNGs generateSyntheticSequence writes; named
// like the KITTI sequence ("0000").
std::unique_ptr<SequenceSource> openSyntheticSource(const SyntheticSceneParams& params);

// What generateSyntheticSequence wrote.
struct SyntheticSequenceOutput {
  std::string image_dir;   // <out>/image_02/SSSS
  std::string label_file;  // <out>/label_02/SSSS.txt
  int frames = 0;
  int labels = 0;  // label rows written
  int tracks = 0;  // distinct labelled ids
};

// Writes <out_dir>/image_02/SSSS/NNNNNN.png and <out_dir>/label_02/SSSS.txt
// (KITTI tracking layout, type "Car", integer truncation and occlusion levels
// as in KITTI tracking labels). Byte-identical for the same params.
SyntheticSequenceOutput generateSyntheticSequence(const SyntheticSceneParams& params, const std::string& out_dir);

}  // namespace odamot::io
