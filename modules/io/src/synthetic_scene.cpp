#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "odamot/common/error.hpp"
#include "odamot/common/header.hpp"
#include "odamot/common/random.hpp"
#include "odamot/io/sequence_source.hpp"
#include "odamot/io/synthetic.hpp"

namespace odamot::io {
namespace {

// Independent random streams, so that geometry never depends on the style and
// no draw depends on the order in which frames are rendered.
enum Stream : uint64_t { kTrajectories = 1, kCarShape = 2, kCarColour = 3, kBackground = 4, kNoise = 5 };

// Sprites are drawn once at this height and resized per frame.
constexpr int kSpriteHeight = 160;

// Smooth random field in about [-1, 1]: three octaves of bicubic-interpolated
// uniform noise, the coarsest with the given wavelength (px).
cv::Mat smoothNoise(cv::Size size, double wavelength, Rng& rng) {
  cv::Mat sum = cv::Mat::zeros(size, CV_32F);
  double weight = 1.0, total = 0.0;
  for (int octave = 0; octave < 3; ++octave, wavelength /= 2, weight /= 2) {
    const double step = std::max(wavelength, 1.0);
    const cv::Size grid(static_cast<int>(size.width / step) + 3, static_cast<int>(size.height / step) + 3);
    cv::Mat coarse(grid, CV_32F);
    for (int i = 0; i < coarse.rows; ++i) {
      for (int j = 0; j < coarse.cols; ++j) coarse.at<float>(i, j) = static_cast<float>(2 * rng.uniform() - 1);
    }
    cv::Mat fine;
    cv::resize(coarse, fine, cv::Size(static_cast<int>(grid.width * step), static_cast<int>(grid.height * step)), 0, 0,
               cv::INTER_CUBIC);
    sum += weight * fine(cv::Rect(cv::Point(0, 0), size));
    total += weight;
  }
  return sum / total;
}

// Multiplies every channel of `image` by (1 + contrast * noise).
void modulate(cv::Mat& image, const cv::Mat& noise, double contrast) {
  for (int i = 0; i < image.rows; ++i) {
    auto* px = image.ptr<cv::Vec3b>(i);
    const auto* n = noise.ptr<float>(i);
    for (int j = 0; j < image.cols; ++j) {
      const double f = 1.0 + contrast * n[j];
      for (int c = 0; c < 3; ++c) px[j][c] = cv::saturate_cast<uchar>(px[j][c] * f);
    }
  }
}

cv::Scalar toScalar(const cv::Vec3b& c) { return {double(c[0]), double(c[1]), double(c[2])}; }

cv::Vec3b jitter(const cv::Vec3b& c, int amount, Rng& rng) {
  cv::Vec3b out;
  const int shift = static_cast<int>(rng.below(2 * amount + 1)) - amount;  // brightness
  for (int k = 0; k < 3; ++k) {
    const int hue = static_cast<int>(rng.below(amount + 1)) - amount / 2;
    out[k] = cv::saturate_cast<uchar>(c[k] + shift + hue);
  }
  return out;
}

cv::Point pt(double x, double y) { return {static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y))}; }

// A car seen from the side, facing right: the part structure every car shares.
struct CarShape {
  double aspect;
  double cabin_left, cabin_right, roof_left, roof_right;  // fractions of the width
  double body_top;                                        // fraction of the height
  double wheel_radius;                                    // fraction of the height
};

struct Sprite {
  cv::Mat colour;  // CV_8UC3
  cv::Mat alpha;   // CV_8U, 255 inside the silhouette
};

Sprite drawCar(const CarShape& shape, bool facing_right, const SyntheticStyle& style, Rng& rng) {
  const int h = kSpriteHeight;
  const int w = static_cast<int>(std::lround(shape.aspect * h));
  Sprite s{cv::Mat(h, w, CV_8UC3, cv::Scalar::all(0)), cv::Mat::zeros(h, w, CV_8U)};
  const cv::Vec3b body = jitter(style.body_colors[rng.below(style.body_colors.size())], 24, rng);
  auto fill = [&](const std::vector<cv::Point>& poly, const cv::Scalar& colour) {
    cv::fillPoly(s.colour, std::vector<std::vector<cv::Point>>{poly}, colour, cv::LINE_AA);
    cv::fillPoly(s.alpha, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(255), cv::LINE_AA);
  };
  const double body_top = shape.body_top * h, body_bottom = 0.86 * h;
  // Cabin, touching the top edge; body, touching the left and right edges.
  fill({pt(shape.cabin_left * w, body_top + 2), pt(shape.roof_left * w, 0), pt(shape.roof_right * w, 0),
        pt(shape.cabin_right * w, body_top + 2)},
       toScalar(body));
  const double r = 0.09 * h;
  fill({pt(0, body_top + r), pt(r, body_top), pt(w - 1 - 1.6 * r, body_top), pt(w - 1, body_top + 1.4 * r),
        pt(w - 1, body_bottom), pt(0, body_bottom)},
       toScalar(body));
  // Shading: the lower body is darker.
  cv::Mat lower = s.colour(cv::Rect(0, static_cast<int>(0.68 * h), w, static_cast<int>(body_bottom - 0.68 * h)));
  lower.convertTo(lower, -1, 0.75);
  // Two windows split by a pillar, inset in the cabin.
  const double inset = 0.05 * h, pillar = 0.5 * (shape.cabin_left + shape.cabin_right) * w;
  const cv::Scalar glass = toScalar(jitter(style.window_color, 12, rng));
  cv::fillPoly(s.colour,
               std::vector<std::vector<cv::Point>>{
                   {pt(shape.cabin_left * w + 2.2 * inset, body_top), pt(shape.roof_left * w + 1.2 * inset, inset),
                    pt(pillar - 0.6 * inset, inset), pt(pillar - 0.6 * inset, body_top)},
                   {pt(pillar + 0.6 * inset, body_top), pt(pillar + 0.6 * inset, inset),
                    pt(shape.roof_right * w - 1.2 * inset, inset), pt(shape.cabin_right * w - 2.2 * inset, body_top)}},
               glass, cv::LINE_AA);
  // Door line, head light (front) and tail light (back).
  cv::line(s.colour, pt(pillar, body_top + 3), pt(pillar, body_bottom - 6), toScalar(body) * 0.55, 2, cv::LINE_AA);
  cv::rectangle(s.colour, pt(w - 0.05 * w, body_top + 1.5 * r), pt(w - 2, body_top + 2.5 * r),
                cv::Scalar(200, 240, 255), cv::FILLED, cv::LINE_AA);
  cv::rectangle(s.colour, pt(1, body_top + 1.2 * r), pt(0.035 * w, body_top + 2.3 * r), cv::Scalar(30, 30, 200),
                cv::FILLED, cv::LINE_AA);
  // Wheels touching the bottom edge, with a lighter hub.
  const int radius = static_cast<int>(std::lround(shape.wheel_radius * h));
  for (double cx : {0.2 * w, 0.8 * w}) {
    const cv::Point centre = pt(cx, h - 1 - radius);
    const cv::Scalar tyre = toScalar(style.tyre_color);
    cv::circle(s.colour, centre, radius, tyre, cv::FILLED, cv::LINE_AA);
    cv::circle(s.alpha, centre, radius, cv::Scalar(255), cv::FILLED, cv::LINE_AA);
    cv::circle(s.colour, centre, radius / 2, tyre * 0.5 + cv::Scalar::all(90), cv::FILLED, cv::LINE_AA);
  }
  modulate(s.colour, smoothNoise(s.colour.size(), 14, rng), style.object_texture_contrast);
  if (!facing_right) {
    cv::flip(s.colour, s.colour, 1);
    cv::flip(s.alpha, s.alpha, 1);
  }
  return s;
}

// One car over its lifetime: world position per frame from first_frame on.
struct CarTrack {
  int id = 0;
  int first_frame = 0;
  bool facing_right = true;
  CarShape shape{};
  std::vector<double> centre_x;  // world x of the box centre
  std::vector<double> bottom;    // world y of the bottom edge

  bool aliveAt(int frame) const {
    return frame >= first_frame && frame < first_frame + static_cast<int>(centre_x.size());
  }
};

struct Camera {
  double pan = 0;   // world x shift
  double zoom = 1;  // about (width / 2, horizon)
};

}  // namespace

struct SyntheticScene::Impl {
  SyntheticSceneParams p;
  double horizon_y = 0;
  std::vector<CarTrack> tracks;
  std::vector<Sprite> sprites;  // per track
  cv::Mat world;                // background in world coordinates (CV_8UC3)
  double world_x0 = 0;          // world x of world column 0
  cv::Mat gamma_lut;

  explicit Impl(const SyntheticSceneParams& params) : p(params) {
    p.validate();
    horizon_y = p.horizon * p.height;
    simulate();
    drawBackground();
    for (const auto& t : tracks) {
      Rng colour = Rng::forStream(static_cast<uint64_t>(p.seed), kCarColour, static_cast<uint64_t>(t.id));
      sprites.push_back(drawCar(t.shape, t.facing_right, p.style, colour));
    }
    gamma_lut = cv::Mat(1, 256, CV_8U);
    for (int v = 0; v < 256; ++v) {
      gamma_lut.at<uchar>(v) = cv::saturate_cast<uchar>(255.0 * std::pow(v / 255.0, p.style.gamma));
    }
  }

  Camera camera(int frame) const {
    const double t = frame / p.fps;
    return {p.pan_speed * t, 1.0 + p.zoom_rate * t};
  }

  double carHeight(double bottom) const { return p.height_scale * (bottom - horizon_y); }

  // The car's box in image pixels, with integer corners.
  Box imageBox(const CarTrack& t, int frame) const {
    const Camera cam = camera(frame);
    const int k = frame - t.first_frame;
    const double h = carHeight(t.bottom[k]) * cam.zoom;
    const double w = t.shape.aspect * h;
    const double u = (t.centre_x[k] - cam.pan - p.width / 2.0) * cam.zoom + p.width / 2.0;
    const double v = (t.bottom[k] - horizon_y) * cam.zoom + horizon_y;
    const double x0 = std::round(u - w / 2), x1 = std::round(u + w / 2);
    const double y1 = std::round(v), y0 = std::round(v - h);
    return Box::fromCorners(x0, y0, std::max(x1, x0 + 2), std::max(y1, y0 + 2));
  }

  // Horizontal speed on the image of a car, px/s, relative to the panning camera (at zoom 1).
  double relativeSpeed(double speed, double bottom, bool right) const {
    const double perspective = (bottom - horizon_y) / (p.height - horizon_y);
    return (right ? 1 : -1) * speed * perspective - p.pan_speed;
  }

  void simulate() {
    Rng rng = Rng::forStream(static_cast<uint64_t>(p.seed), kTrajectories);
    const double far = p.far_bottom * p.height, near = p.near_bottom * p.height;
    struct Motion {
      double speed, depth_speed;
    };
    std::vector<Motion> motion;
    std::vector<int> alive;
    auto spawn = [&](int frame, bool inside) {
      CarTrack t;
      t.id = static_cast<int>(tracks.size());
      t.first_frame = frame;
      t.facing_right = rng.uniform() < 0.5;
      const double bottom = far + (near - far) * rng.uniform();
      const double speed = p.min_speed + (p.max_speed - p.min_speed) * rng.uniform();
      const double depth_speed = p.depth_speed * (2 * rng.uniform() - 1);
      Rng shape_rng = Rng::forStream(static_cast<uint64_t>(p.seed), kCarShape, static_cast<uint64_t>(t.id));
      t.shape.aspect = p.min_aspect + (p.max_aspect - p.min_aspect) * shape_rng.uniform();
      t.shape.cabin_left = 0.16 + 0.08 * shape_rng.uniform();
      t.shape.cabin_right = 0.74 + 0.1 * shape_rng.uniform();
      t.shape.roof_left = t.shape.cabin_left + 0.1 + 0.06 * shape_rng.uniform();
      t.shape.roof_right = t.shape.cabin_right - 0.08 - 0.08 * shape_rng.uniform();
      t.shape.body_top = 0.4 + 0.06 * shape_rng.uniform();
      t.shape.wheel_radius = 0.16 + 0.03 * shape_rng.uniform();
      const Camera cam = camera(frame);
      const double half_view = p.width / 2.0 / cam.zoom;
      const double view_left = cam.pan + p.width / 2.0 - half_view, view_right = view_left + 2 * half_view;
      const double half_car = t.shape.aspect * carHeight(bottom) / 2;
      const double rel = relativeSpeed(speed, bottom, t.facing_right);
      if (inside) {
        t.centre_x.push_back(view_left + half_car + (view_right - view_left - 2 * half_car) * rng.uniform());
      } else {
        // Enter from the side the car moves away from, relative to the camera: its
        // leading edge shows one frame's motion into the image.
        if (std::fabs(rel) < 0.1 * std::max(p.min_speed, 1.0)) return;  // would creep along the edge
        const double step = std::fabs(rel) / p.fps;
        t.centre_x.push_back(rel > 0 ? view_left - half_car + step : view_right + half_car - step);
      }
      t.bottom.push_back(bottom);
      tracks.push_back(t);
      motion.push_back({speed, depth_speed});
      alive.push_back(t.id);
    };
    for (int i = 0; i < p.initial_objects; ++i) spawn(0, true);
    const double spawn_probability = std::min(1.0, p.spawn_rate / p.fps);
    for (int frame = 1; frame < p.frames; ++frame) {
      std::vector<int> still_alive;
      for (int id : alive) {
        CarTrack& t = tracks[id];
        Motion& m = motion[id];
        double bottom = t.bottom.back() + m.depth_speed / p.fps;
        if (bottom < far || bottom > near) {  // stay on the street: turn back
          m.depth_speed = -m.depth_speed;
          bottom = std::clamp(bottom, far, near);
        }
        const double perspective = (bottom - horizon_y) / (p.height - horizon_y);
        t.centre_x.push_back(t.centre_x.back() + (t.facing_right ? 1 : -1) * m.speed * perspective / p.fps);
        t.bottom.push_back(bottom);
        // A car leaves once it is wholly outside the image and moving away from it.
        const Box b = imageBox(t, frame);
        const double rel = relativeSpeed(m.speed, bottom, t.facing_right);
        const bool gone = (b.x2() <= 0 && rel <= 0) || (b.x >= p.width && rel >= 0);
        if (gone) {
          t.centre_x.pop_back();
          t.bottom.pop_back();
        } else {
          still_alive.push_back(id);
        }
      }
      alive = std::move(still_alive);
      if (static_cast<int>(alive.size()) < p.max_objects && rng.uniform() < spawn_probability) spawn(frame, false);
    }
  }

  void drawBackground() {
    Rng rng = Rng::forStream(static_cast<uint64_t>(p.seed), kBackground);
    const SyntheticStyle& s = p.style;
    const double pan_total = p.pan_speed * (p.frames - 1) / p.fps;
    const int margin = 16;
    world_x0 = std::min(0.0, pan_total) - margin;
    const int world_width = static_cast<int>(std::ceil(std::fabs(pan_total))) + p.width + 2 * margin;
    world = cv::Mat(p.height, world_width, CV_8UC3);
    const int horizon_row = static_cast<int>(horizon_y);
    for (int i = 0; i < p.height; ++i) {
      cv::Vec3b colour = s.road_color;
      if (i < horizon_row) {
        const double a = static_cast<double>(i) / std::max(horizon_row, 1);
        for (int c = 0; c < 3; ++c) {
          colour[c] = cv::saturate_cast<uchar>((1 - a) * s.sky_top[c] + a * s.sky_horizon[c]);
        }
      }
      world.row(i).setTo(toScalar(colour));
    }
    // A row of buildings with windows along the horizon.
    const int ground_top = horizon_row + static_cast<int>(0.03 * p.height);
    const cv::Rect world_rect(0, 0, world_width, p.height);
    for (int x = 0; x < world_width;) {
      const int w = 50 + static_cast<int>(rng.below(140));
      const int h = static_cast<int>((0.12 + 0.3 * rng.uniform()) * p.height);
      const cv::Rect building = cv::Rect(x, std::max(0, ground_top - h), w - 4, std::min(h, ground_top)) & world_rect;
      world(building).setTo(toScalar(jitter(s.building_color, 40, rng)));
      const cv::Scalar window = toScalar(jitter(s.window_color, 30, rng));
      for (int wy = building.y + 8; wy + 10 < building.br().y - 6; wy += 18) {
        for (int wx = building.x + 6; wx + 10 < building.br().x - 4; wx += 16) {
          if (rng.uniform() < 0.8) cv::rectangle(world, cv::Rect(wx, wy, 9, 10), window, cv::FILLED);
        }
      }
      x += w;
    }
    // Pavement, kerb and a dashed lane marking.
    const int kerb = ground_top + static_cast<int>(0.06 * p.height);
    world(cv::Rect(0, ground_top, world_width, kerb - ground_top)).setTo(toScalar(s.road_color) * 1.25);
    cv::line(world, {0, kerb}, {world_width, kerb}, toScalar(s.marking_color) * 0.8, 2);
    const int lane = static_cast<int>(horizon_y + 0.55 * (p.height - horizon_y));
    for (int x = 0; x < world_width; x += 80) {
      cv::rectangle(world, cv::Rect(x, lane, 40, std::max(2, p.height / 100)), toScalar(s.marking_color), cv::FILLED);
    }
    modulate(world, smoothNoise(world.size(), s.texture_wavelength, rng), s.texture_contrast);
  }

  SyntheticFrame render(int frame) const {
    if (frame < 0 || frame >= p.frames) {
      throw std::out_of_range("synthetic frame " + std::to_string(frame) + " is outside [0, " +
                              std::to_string(p.frames) + ")");
    }
    SyntheticFrame out;
    out.index = frame;
    const Camera cam = camera(frame);
    // Background: image (u, v) shows world (x, y) with u = (x - pan - W/2) * zoom + W/2, v = (y - h) * zoom + h.
    const cv::Matx23d image_to_world(1 / cam.zoom, 0, p.width / 2.0 * (1 - 1 / cam.zoom) + cam.pan - world_x0, 0,
                                     1 / cam.zoom, horizon_y * (1 - 1 / cam.zoom));
    cv::warpAffine(world, out.image, image_to_world, cv::Size(p.width, p.height),
                   cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REFLECT);
    out.object_index = cv::Mat::zeros(p.height, p.width, CV_16U);

    std::vector<const CarTrack*> present;
    for (const auto& t : tracks) {
      if (t.aliveAt(frame)) present.push_back(&t);
    }
    // Painter's order: farther cars (smaller bottom) first.
    std::stable_sort(present.begin(), present.end(), [frame](const CarTrack* a, const CarTrack* b) {
      return a->bottom[frame - a->first_frame] < b->bottom[frame - b->first_frame];
    });
    const cv::Rect image_rect(0, 0, p.width, p.height);
    for (const CarTrack* t : present) {
      SyntheticObject o;
      o.id = t->id;
      o.full_box = imageBox(*t, frame);
      const cv::Rect box(static_cast<int>(o.full_box.x), static_cast<int>(o.full_box.y), static_cast<int>(o.full_box.w),
                         static_cast<int>(o.full_box.h));
      const Sprite& sprite = sprites[t->id];
      const int interpolation = box.height < kSpriteHeight ? cv::INTER_AREA : cv::INTER_LINEAR;
      cv::Mat colour, alpha;
      cv::resize(sprite.colour, colour, box.size(), 0, 0, interpolation);
      cv::resize(sprite.alpha, alpha, box.size(), 0, 0, interpolation);
      o.pixels = cv::countNonZero(alpha >= 128);
      const cv::Rect visible = box & image_rect;
      if (visible.area() > 0) {
        const cv::Rect local(visible.tl() - box.tl(), visible.size());
        o.pixels_in_image = cv::countNonZero(alpha(local) >= 128);
        const uint16_t index = static_cast<uint16_t>(out.objects.size() + 1);
        for (int i = 0; i < visible.height; ++i) {
          auto* dst = out.image.ptr<cv::Vec3b>(visible.y + i) + visible.x;
          auto* ids = out.object_index.ptr<uint16_t>(visible.y + i) + visible.x;
          const auto* src = colour.ptr<cv::Vec3b>(local.y + i) + local.x;
          const auto* a = alpha.ptr<uchar>(local.y + i) + local.x;
          for (int j = 0; j < visible.width; ++j) {
            if (a[j] == 0) continue;
            // The sprite's colour is premultiplied by its alpha (drawn anti-aliased over black).
            for (int c = 0; c < 3; ++c) {
              dst[j][c] = cv::saturate_cast<uchar>(src[j][c] + (dst[j][c] * (255 - a[j]) + 127) / 255);
            }
            if (a[j] >= 128) ids[j] = index;
          }
        }
      }
      out.objects.push_back(o);
    }
    countVisiblePixels(out);
    for (auto& o : out.objects) label(o, frame);
    applyStyle(out.image, frame);
    return out;
  }

  static void countVisiblePixels(SyntheticFrame& f) {
    std::vector<int> counts(f.objects.size() + 1, 0);
    for (int i = 0; i < f.object_index.rows; ++i) {
      const auto* ids = f.object_index.ptr<uint16_t>(i);
      for (int j = 0; j < f.object_index.cols; ++j) ++counts[ids[j]];
    }
    for (std::size_t k = 0; k < f.objects.size(); ++k) f.objects[k].pixels_visible = counts[k + 1];
  }

  // KITTI tracking levels: truncation 0 (inside), 1 (at most half outside), 2 (more);
  // occlusion 0 (under 5 % of its in-image pixels hidden), 1 (at most half), 2 (more).
  void label(SyntheticObject& o, int frame) const {
    if (o.pixels == 0) return;
    o.labelled = o.pixels_visible >= p.min_visible_fraction * o.pixels && o.pixels_visible > 0;
    if (!o.labelled) return;
    const double outside = 1.0 - static_cast<double>(o.pixels_in_image) / o.pixels;
    const double hidden = 1.0 - static_cast<double>(o.pixels_visible) / o.pixels_in_image;
    KittiObject& k = o.label;
    k.frame = frame;
    k.id = o.id;
    k.type = "Car";
    k.truncated = outside <= 0 ? 0 : outside <= 0.5 ? 1 : 2;
    k.occluded = hidden < 0.05 ? 0 : hidden <= 0.5 ? 1 : 2;
    k.box = clip(o.full_box, p.width, p.height);
  }

  // Illumination (gamma, gain with a horizontal gradient, tint), blur, then sensor noise.
  void applyStyle(cv::Mat& image, int frame) const {
    const SyntheticStyle& s = p.style;
    cv::LUT(image, gamma_lut, image);
    std::vector<cv::Vec3f> column_gain(p.width);
    for (int j = 0; j < p.width; ++j) {
      const double g = s.gain * (1 + s.illumination_gradient * (static_cast<double>(j) / p.width - 0.5));
      for (int c = 0; c < 3; ++c) column_gain[j][c] = static_cast<float>(std::max(0.0, g * s.tint[c]));
    }
    for (int i = 0; i < image.rows; ++i) {
      auto* px = image.ptr<cv::Vec3b>(i);
      for (int j = 0; j < image.cols; ++j) {
        for (int c = 0; c < 3; ++c) px[j][c] = cv::saturate_cast<uchar>(px[j][c] * column_gain[j][c]);
      }
    }
    if (s.blur_sigma > 0) cv::GaussianBlur(image, image, cv::Size(), s.blur_sigma);
    if (s.noise_sigma > 0) {
      // Approximately Gaussian noise: the sum of four uniform bytes has variance 4 * (256^2 - 1) / 12.
      Rng rng = Rng::forStream(static_cast<uint64_t>(p.seed), kNoise, static_cast<uint64_t>(frame));
      const double scale = s.noise_sigma / std::sqrt(4 * (256.0 * 256.0 - 1) / 12);
      for (int i = 0; i < image.rows; ++i) {
        uchar* px = image.ptr<uchar>(i);
        const int n = image.cols * 3;
        for (int j = 0; j < n; j += 2) {
          const uint64_t bits = rng.next();
          for (int half = 0; half < 2 && j + half < n; ++half) {
            const uint64_t b = bits >> (32 * half);
            const int sum = static_cast<int>((b & 255) + ((b >> 8) & 255) + ((b >> 16) & 255) + ((b >> 24) & 255));
            px[j + half] = cv::saturate_cast<uchar>(px[j + half] + (sum - 510) * scale);
          }
        }
      }
    }
  }
};

std::vector<KittiObject> SyntheticFrame::labels() const {
  std::vector<KittiObject> rows;
  for (const auto& o : objects) {
    if (o.labelled) rows.push_back(o.label);
  }
  std::sort(rows.begin(), rows.end(), [](const KittiObject& a, const KittiObject& b) { return a.id < b.id; });
  return rows;
}

SyntheticScene::SyntheticScene(const SyntheticSceneParams& params) : impl_(std::make_unique<Impl>(params)) {}
SyntheticScene::~SyntheticScene() = default;
SyntheticScene::SyntheticScene(SyntheticScene&&) noexcept = default;
SyntheticScene& SyntheticScene::operator=(SyntheticScene&&) noexcept = default;

const SyntheticSceneParams& SyntheticScene::params() const { return impl_->p; }
int SyntheticScene::frameCount() const { return impl_->p.frames; }
SyntheticFrame SyntheticScene::render(int frame) const { return impl_->render(frame); }

namespace {

class SyntheticSource : public SequenceSource {
 public:
  explicit SyntheticSource(const SyntheticSceneParams& params)
      : scene_(params), name_(kittiSequencePaths("", params.sequence).name) {}

  const std::string& name() const override { return name_; }
  double fps() const override { return scene_.params().fps; }
  cv::Size size() const override { return {scene_.params().width, scene_.params().height}; }
  int frameCount() const override { return scene_.frameCount(); }

  bool next(Frame& frame) override {
    if (next_ >= scene_.frameCount()) return false;
    frame.index = next_;
    frame.utime = frameTimestampUs(next_, fps());
    frame.image = scene_.render(next_).image;
    ++next_;
    return true;
  }

 private:
  SyntheticScene scene_;
  std::string name_;
  int next_ = 0;
};

}  // namespace

std::unique_ptr<SequenceSource> openSyntheticSource(const SyntheticSceneParams& params) {
  return std::make_unique<SyntheticSource>(params);
}

SyntheticSequenceOutput generateSyntheticSequence(const SyntheticSceneParams& params, const std::string& out_dir) {
  const SyntheticScene scene(params);
  const KittiSequencePaths paths = kittiSequencePaths(out_dir, params.sequence);
  std::error_code ec;
  std::filesystem::create_directories(paths.image_dir, ec);
  if (ec) throw InputError(paths.image_dir, 0, "cannot create folder: " + ec.message());
  // Sensor noise makes images hardly compressible: favour speed.
  const std::vector<int> png_params{cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY,
                                    cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY};
  // Frames are independent, so workers render and write them in any order; each
  // file and each frame's labels depend on the frame alone.
  std::vector<std::vector<KittiObject>> labels(static_cast<std::size_t>(scene.frameCount()));
  std::atomic<int> next_frame{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto work = [&] {
    for (int frame = next_frame++; frame < scene.frameCount(); frame = next_frame++) {
      try {
        const SyntheticFrame f = scene.render(frame);
        char name[16];
        std::snprintf(name, sizeof name, "%06d.png", frame);
        const std::string file = (std::filesystem::path(paths.image_dir) / name).string();
        if (!cv::imwrite(file, f.image, png_params)) throw InputError(file, 0, "cannot write image");
        labels[static_cast<std::size_t>(frame)] = f.labels();
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next_frame = scene.frameCount();
      }
    }
  };
  std::vector<std::thread> workers;
  for (int i = 1; i < params.threads; ++i) workers.emplace_back(work);
  work();
  for (auto& w : workers) w.join();
  if (error) std::rethrow_exception(error);

  std::vector<KittiObject> rows;
  std::set<int> ids;
  for (auto& frame_rows : labels) {
    for (auto& row : frame_rows) {
      ids.insert(row.id);
      rows.push_back(std::move(row));
    }
  }
  writeKittiLabels(paths.label_file, rows);
  return {paths.image_dir, paths.label_file, scene.frameCount(), static_cast<int>(rows.size()),
          static_cast<int>(ids.size())};
}

}  // namespace odamot::io
