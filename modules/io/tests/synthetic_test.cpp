#include <algorithm>
#include <filesystem>
#include <map>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "odamot/common/config.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/io/sequence_source.hpp"
#include "odamot/io/synthetic.hpp"
#include "test_files.hpp"

namespace odamot::io {
namespace {

namespace fs = std::filesystem;
using testing::freshDir;
using testing::readText;

SyntheticSceneParams smallScene(int seed) {
  SyntheticSceneParams p;
  p.seed = seed;
  p.width = 480;
  p.height = 160;
  p.frames = 12;
  return p;
}

TEST(Synthetic, SameSeedGivesByteIdenticalFilesWhateverTheThreadCount) {
  const auto dir = freshDir();
  SyntheticSceneParams one_thread = smallScene(7), three_threads = smallScene(7);
  one_thread.threads = 1;
  three_threads.threads = 3;
  const auto a = generateSyntheticSequence(one_thread, (dir / "a").string());
  const auto b = generateSyntheticSequence(three_threads, (dir / "b").string());
  const auto c = generateSyntheticSequence(smallScene(8), (dir / "c").string());
  ASSERT_EQ(a.frames, 12);
  EXPECT_GT(a.labels, 0);
  EXPECT_EQ(readText(a.label_file), readText(b.label_file));
  EXPECT_NE(readText(a.label_file), readText(c.label_file));
  for (int f = 0; f < a.frames; ++f) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d.png", f);
    const std::string png_a = readText(fs::path(a.image_dir) / name);
    ASSERT_FALSE(png_a.empty());
    EXPECT_EQ(png_a, readText(fs::path(b.image_dir) / name)) << name;
    EXPECT_NE(png_a, readText(fs::path(c.image_dir) / name)) << name;
  }
  EXPECT_EQ(a.image_dir, (dir / "a" / "image_02" / "0000").string());
}

TEST(Synthetic, WrittenSequenceReadsBackAsKitti) {
  const auto dir = freshDir();
  SyntheticSceneParams p = smallScene(3);
  p.sequence = 12;
  const auto out = generateSyntheticSequence(p, dir.string());
  auto source = openKittiSequence(dir.string(), 12);
  EXPECT_EQ(source->name(), "0012");
  EXPECT_EQ(source->size(), cv::Size(480, 160));
  EXPECT_EQ(source->frameCount(), 12);
  const SyntheticScene scene(p);
  const auto rows = readKittiFile(out.label_file);
  ASSERT_EQ(static_cast<int>(rows.size()), out.labels);
  std::vector<KittiObject> expected;
  for (Frame f; source->next(f);) {
    const SyntheticFrame rendered = scene.render(f.index);
    EXPECT_EQ(cv::norm(rendered.image, f.image, cv::NORM_INF), 0) << "frame " << f.index;  // PNG is lossless
    for (auto& row : rendered.labels()) expected.push_back(row);
  }
  ASSERT_EQ(rows.size(), expected.size());
  // The in-memory source gives the same frames as the files.
  auto in_memory = openSyntheticSource(p);
  auto files = openKittiSequence(dir.string(), 12);
  EXPECT_EQ(in_memory->name(), "0012");
  EXPECT_EQ(in_memory->size(), files->size());
  EXPECT_EQ(in_memory->frameCount(), files->frameCount());
  for (Frame a, b; files->next(b);) {
    ASSERT_TRUE(in_memory->next(a));
    EXPECT_EQ(a.index, b.index);
    EXPECT_EQ(a.utime, b.utime);
    EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0);
  }
  Frame end;
  EXPECT_FALSE(in_memory->next(end));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].frame, expected[i].frame);
    EXPECT_EQ(rows[i].id, expected[i].id);
    EXPECT_EQ(rows[i].type, "Car");
    EXPECT_EQ(rows[i].box, expected[i].box);  // integer corners survive the 6-decimal text exactly
    EXPECT_EQ(rows[i].occluded, expected[i].occluded);
    EXPECT_EQ(rows[i].truncated, expected[i].truncated);
  }
}

// Recomputes each object's visibility from the rendered index map and checks
// the labels against it, over a default-sized 100-frame scene.
TEST(Synthetic, LabelsAgreeWithWhatIsDrawn) {
  const SyntheticScene scene{SyntheticSceneParams{}};
  const auto& p = scene.params();
  std::map<int, std::pair<int, int>> lifetime;  // id -> first, last labelled frame
  std::map<int, std::pair<double, double>> heights;
  int occluded = 0, truncated = 0, hidden = 0;
  for (int frame = 0; frame < scene.frameCount(); ++frame) {
    const SyntheticFrame f = scene.render(frame);
    ASSERT_EQ(f.image.size(), cv::Size(p.width, p.height));
    ASSERT_EQ(f.image.type(), CV_8UC3);
    for (std::size_t k = 0; k < f.objects.size(); ++k) {
      const SyntheticObject& o = f.objects[k];
      cv::Mat mine = f.object_index == static_cast<int>(k + 1);
      const int visible = cv::countNonZero(mine);
      ASSERT_EQ(visible, o.pixels_visible);
      ASSERT_LE(o.pixels_visible, o.pixels_in_image);
      ASSERT_LE(o.pixels_in_image, o.pixels);
      if (!o.labelled) {
        EXPECT_LT(visible, p.min_visible_fraction * o.pixels + 1) << "frame " << frame << " id " << o.id;
        hidden += o.pixels_in_image > 0;
        continue;
      }
      ASSERT_GT(visible, 0);
      const KittiObject& l = o.label;
      EXPECT_EQ(l.frame, frame);
      EXPECT_EQ(l.id, o.id);
      // The box lies inside the image and holds every visible pixel of the object.
      EXPECT_GE(l.box.x, 0);
      EXPECT_GE(l.box.y, 0);
      EXPECT_LE(l.box.x2(), p.width);
      EXPECT_LE(l.box.y2(), p.height);
      const cv::Rect bounds = cv::boundingRect(mine);
      EXPECT_GE(bounds.x, l.box.x);
      EXPECT_GE(bounds.y, l.box.y);
      EXPECT_LE(bounds.br().x, l.box.x2());
      EXPECT_LE(bounds.br().y, l.box.y2());
      const double hidden_fraction = 1.0 - static_cast<double>(visible) / o.pixels_in_image;
      EXPECT_EQ(l.occluded, hidden_fraction < 0.05 ? 0 : hidden_fraction <= 0.5 ? 1 : 2) << hidden_fraction;
      const bool inside =
          o.full_box.x >= 0 && o.full_box.y >= 0 && o.full_box.x2() <= p.width && o.full_box.y2() <= p.height;
      if (inside) {
        EXPECT_EQ(l.truncated, 0);
      }
      occluded += l.occluded > 0;
      truncated += l.truncated > 0;
      auto [it, fresh] = lifetime.emplace(o.id, std::make_pair(frame, frame));
      it->second.second = frame;
      auto [h, first] = heights.emplace(o.id, std::make_pair(o.full_box.h, o.full_box.h));
      h->second.first = std::min(h->second.first, o.full_box.h);
      h->second.second = std::max(h->second.second, o.full_box.h);
    }
  }
  // The scene exercises what trackers must handle.
  EXPECT_GT(occluded, 5) << "partial occlusions";
  EXPECT_GT(truncated, 5) << "objects at the image border";
  int entering = 0, leaving = 0, rescaled = 0;
  for (const auto& [id, span] : lifetime) {
    entering += span.first > 0;
    leaving += span.second < scene.frameCount() - 1;
    rescaled += heights[id].second > 1.1 * heights[id].first;
  }
  EXPECT_GE(entering, 2);
  EXPECT_GE(leaving, 1);
  EXPECT_GE(rescaled, 2);
  EXPECT_GT(hidden, 0) << "objects in the image but too hidden to be labelled";
}

TEST(Synthetic, CameraPansTheBackground) {
  SyntheticSceneParams p;
  p.initial_objects = 0;
  p.spawn_rate = 0;
  p.zoom_rate = 0;
  p.pan_speed = 30;  // px/s, 3 px per frame at 10 Hz
  p.style.noise_sigma = 0;
  const SyntheticScene scene(p);
  cv::Mat a, b;
  cv::cvtColor(scene.render(0).image, a, cv::COLOR_BGR2GRAY);
  cv::cvtColor(scene.render(10).image, b, cv::COLOR_BGR2GRAY);
  a.convertTo(a, CV_64F);
  b.convertTo(b, CV_64F);
  const cv::Point2d shift = cv::phaseCorrelate(a, b);
  EXPECT_NEAR(shift.x, -30.0, 1.0);  // panning right moves the scene left by 30 px in one second
  EXPECT_NEAR(shift.y, 0.0, 1.0);
}

struct ImageStats {
  cv::Scalar mean, stddev;
  double sharpness;  // variance of the Laplacian
};

ImageStats statsOf(const cv::Mat& image) {
  ImageStats s;
  cv::meanStdDev(image, s.mean, s.stddev);
  cv::Mat grey, laplacian;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  cv::Laplacian(grey, laplacian, CV_64F);
  cv::Scalar m, sd;
  cv::meanStdDev(laplacian, m, sd);
  s.sharpness = sd[0] * sd[0];
  return s;
}

TEST(Synthetic, SourceAndTargetShareGeometryButNotAppearance) {
  SyntheticSceneParams source = smallScene(5);
  source.width = 1242;
  source.height = 375;
  SyntheticSceneParams target = source;
  target.style = SyntheticStyle::target();
  const SyntheticScene a(source), b(target);
  for (int frame : {0, 11}) {
    const SyntheticFrame fa = a.render(frame), fb = b.render(frame);
    const auto la = fa.labels(), lb = fb.labels();
    ASSERT_EQ(la.size(), lb.size());
    for (std::size_t i = 0; i < la.size(); ++i) EXPECT_EQ(la[i], lb[i]);
    const ImageStats sa = statsOf(fa.image), sb = statsOf(fb.image);
    const double brightness_a = (sa.mean[0] + sa.mean[1] + sa.mean[2]) / 3;
    const double brightness_b = (sb.mean[0] + sb.mean[1] + sb.mean[2]) / 3;
    EXPECT_LT(brightness_b, brightness_a - 40) << "the target is darker";
    EXPECT_GT(sb.mean[0] - sb.mean[2], sa.mean[0] - sa.mean[2]) << "the target is bluer";
    EXPECT_GT(cv::norm(fa.image, fb.image, cv::NORM_L1) / fa.image.total(), 100.0);
    // Blur lowers the edge energy; at the pixel scale the target's noise adds some back,
    // so compare edges on a blurred copy of both.
    cv::Mat ba, bb;
    cv::GaussianBlur(fa.image, ba, cv::Size(), 1.0);
    cv::GaussianBlur(fb.image, bb, cv::Size(), 1.0);
    EXPECT_LT(statsOf(bb).sharpness, 0.5 * statsOf(ba).sharpness);
  }
}

TEST(Synthetic, ParamsFromConfig) {
  const auto section = ConfigSection::loadString(
      "synth:\n  seed: 4\n  frames: 20\n  style: target\n  appearance:\n    noise_sigma: 3\n", "synth.yaml");
  const auto p = SyntheticSceneParams::fromConfig(section.section("synth"));
  EXPECT_EQ(p.seed, 4);
  EXPECT_EQ(p.frames, 20);
  EXPECT_EQ(p.style.name, "target");
  EXPECT_EQ(p.style.noise_sigma, 3);
  EXPECT_EQ(p.style.blur_sigma, SyntheticStyle::target().blur_sigma);
  EXPECT_EQ(p.width, 1242);
  EXPECT_EQ(p.height, 375);
  EXPECT_EQ(p.fps, 10);
  const auto bad = [](const std::string& yaml) {
    try {
      SyntheticSceneParams::fromConfig(ConfigSection::loadString(yaml, "synth.yaml").section("synth"));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(bad("synth:\n  style: night\n"), ::testing::HasSubstr("'night' is not one of: source, target"));
  EXPECT_THAT(bad("synth:\n  appearance:\n    blurr: 1\n"),
              ::testing::HasSubstr("unknown key 'synth.appearance.blurr'"));
  EXPECT_THAT(bad("synth:\n  initial_objects: 9\n  max_objects: 4\n"),
              ::testing::HasSubstr("max_objects must be >= initial_objects"));
  EXPECT_THROW(SyntheticStyle::named("night"), std::invalid_argument);
  EXPECT_THROW(SyntheticScene(smallScene(1)).render(12), std::out_of_range);
}

}  // namespace
}  // namespace odamot::io
