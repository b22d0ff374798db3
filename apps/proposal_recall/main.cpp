// odamot-proposal-recall: recall of ground-truth boxes by object proposals
// (IoU 0.5 and 0.7 against the number of proposals) on the real frames in
// ../shared/data, per method; prints the docs/results.md table. Dense windows
// use the category's DPM root filters: INRIA person (opencv-doc) for the
// pedestrian sets, the VOC 2007 car model (../shared/models) for cars. Head
// proposals (yolo_heads) use the Yolo-Fastest model of config/models with the
// COCO class of the set (person, car), its frames padded as the cnn extractor does.
//
//   odamot proposal-recall [--shared DIR] [--config FILE] [--methods edge_boxes,bing,dense_windows,yolo_heads]
//                          [--datasets kitti17,tud,cars]
//                          [--counts 100,500,1000,2000,4000] [--frame-step N (default 1: every frame)]
//                          [--dense-upsampled 0|1]   (fhog pyramid with the upsampled octave; default 1)
//                          [--cnn-model DIR]         (cfg, weights, coco.names, SHA256SUMS)

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "odamot/common/command_line.hpp"
#include "odamot/common/config.hpp"
#include "odamot/detector/dpm_import.hpp"
#include "odamot/features/cnn.hpp"
#include "odamot/features/fhog.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/io/mot_format.hpp"
#include "odamot/proposals.hpp"

namespace fs = std::filesystem;
using odamot::Box;
using namespace odamot::proposals;

namespace {

struct Frame {
  std::string image_path;
  std::vector<Box> truth;
};

struct Dataset {
  std::string key;  // for --datasets
  std::string name;
  std::string objects;
  std::vector<Frame> frames;
  fs::path dpm_model;      // the category's DPM, whose root filters drive dense windows
  std::string coco_class;  // the class head proposals score
};

// The root filters of a DPM as dense-window filters, and its pyramid interval.
struct DenseModel {
  std::vector<odamot::features::GridFilter> filters;
  int interval = 10;
};

DenseModel loadDenseModel(const fs::path& path, const std::string& category) {
  const auto imported = odamot::detector::importDpmModel(path.string(), category);
  DenseModel m;
  m.interval = imported.interval;
  m.filters = odamot::detector::gridFilters(imported.model);
  return m;
}

std::string frameName(int frame, const char* ext) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06d%s", frame, ext);
  return buf;
}

// KITTI tracking rows of one type for the given frames (DontCare excluded).
std::vector<Frame> kittiFrames(const fs::path& label_file, const std::string& type,
                               const std::vector<std::pair<int, fs::path>>& images) {
  const auto rows = odamot::io::readKittiFile(label_file.string());
  std::vector<Frame> frames;
  for (const auto& [frame, path] : images) {
    Frame f{path.string(), {}};
    for (const auto& r : rows) {
      if (r.frame == frame && r.type == type) f.truth.push_back(r.box);
    }
    if (!f.truth.empty()) frames.push_back(f);
  }
  return frames;
}

const fs::path kInriaPerson = "/usr/share/doc/opencv-doc/examples/dpm/data/inriaperson.xml";

std::vector<Dataset> loadDatasets(const fs::path& shared, int step) {
  std::vector<Dataset> sets;
  const fs::path kitti = shared / "data/kitti_tracking/training";
  {
    std::vector<std::pair<int, fs::path>> images;
    for (int f = 0; f < 145; f += step) images.push_back({f, kitti / "image_02/0017" / frameName(f, ".jpg")});
    sets.push_back({"kitti17", "KITTI 0017", "Pedestrian",
                    kittiFrames(kitti / "label_02/0017.txt", "Pedestrian", images), kInriaPerson, "person"});
  }
  {
    const fs::path seq = shared / "data/mot15/TUD-Campus";
    const auto rows = odamot::io::readMotFile((seq / "gt/gt.txt").string());
    Dataset d{"tud", "TUD-Campus", "pedestrian", {}, kInriaPerson, "person"};
    for (int f = 1; f <= 71; f += step) {
      Frame fr{(seq / "img1" / frameName(f, ".jpg")).string(), {}};
      for (const auto& r : rows) {
        // MOT boxes count pixels from (1, 1).
        if (r.frame == f && r.confidence != 0) fr.truth.push_back({r.box.x - 1, r.box.y - 1, r.box.w, r.box.h});
      }
      if (!fr.truth.empty()) d.frames.push_back(fr);
    }
    sets.push_back(d);
  }
  {
    Dataset d{"cars", "KITTI car frames", "Car", {}, shared / "models/dpm-voc2007/car.xml", "car"};
    for (const auto& [seq, frames] :
         std::vector<std::pair<std::string, std::vector<int>>>{{"0001", {10, 15, 20}}, {"0016", {2, 7, 12}}}) {
      std::vector<std::pair<int, fs::path>> images;
      for (int f : frames) images.push_back({f, shared / "data/kitti_car_frames" / seq / frameName(f, ".png")});
      for (auto& fr : kittiFrames(kitti / "label_02" / (seq + ".txt"), "Car", images)) d.frames.push_back(fr);
    }
    sets.push_back(d);
  }
  return sets;
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

constexpr size_t kNoHit = std::numeric_limits<size_t>::max();

// Index of the first proposal reaching `threshold` IoU with `truth`; kNoHit if none.
size_t firstHit(const Box& truth, const std::vector<Proposal>& proposals, double threshold) {
  for (size_t i = 0; i < proposals.size(); ++i) {
    if (odamot::iou(truth, proposals[i].box) >= threshold) return i;
  }
  return kNoHit;
}

struct RecallOptions {
  fs::path shared = fs::path(ODAMOT_PROPOSALS_DEFAULT_SHARED);
  std::string config_path;
  std::vector<std::string> methods{"edge_boxes", "bing"};
  std::vector<int> counts{100, 500, 1000, 2000, 4000};
  std::vector<std::string> only;
  int step = 1;
  bool dense_upsampled = true;
  fs::path cnn_model = fs::path(ODAMOT_SOURCE_DIR) / "config/models/yolo-fastest-1.1";
};

std::string joinList(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ",") + item;
  return out;
}

const odamot::CommandLineSpec& commandLineSpec() {
  static const odamot::CommandLineSpec spec = [] {
    const RecallOptions defaults;
    std::string counts;
    for (const int c : defaults.counts) counts += (counts.empty() ? "" : ",") + std::to_string(c);
    odamot::CommandLineSpec s("odamot-proposal-recall", "odamot-proposal-recall [options]",
                              "Recall of ground-truth boxes by object proposals (IoU 0.5 and 0.7 against the number "
                              "of proposals) on the real frames in ../shared/data, per method; prints the "
                              "docs/results.md table.");
    s.option("shared", "DIR", "the shared data folder", defaults.shared.string())
        .option("config", "FILE", "a profile whose `proposals` section sets the methods' parameters", "",
                "the ProposalParams defaults")
        .option("methods", "L", "comma-separated: edge_boxes, bing, dense_windows, yolo_heads",
                joinList(defaults.methods))
        .option("datasets", "L", "comma-separated: kitti17, tud, cars", "", "all")
        .option("counts", "L", "comma-separated proposal counts of the table's columns", counts)
        .option("frame-step", "N", "every N-th frame", std::to_string(defaults.step))
        .option("dense-upsampled", "0|1", "dense windows: fhog pyramid with the upsampled octave",
                defaults.dense_upsampled ? "1" : "0")
        .option("cnn-model", "DIR", "head proposals: the Yolo-Fastest folder (cfg, weights, coco.names, SHA256SUMS)",
                defaults.cnn_model.string());
    return s;
  }();
  return spec;
}

// The options; UsageError for a bad one.
RecallOptions parseOptions(const odamot::CommandLine& cl) {
  RecallOptions o;
  o.shared = cl.get("shared");
  o.config_path = cl.get("config");
  o.methods = splitList(cl.get("methods"));
  o.only = splitList(cl.get("datasets"));
  o.counts.clear();
  for (const auto& c : splitList(cl.get("counts"))) {
    char* end = nullptr;
    const long count = std::strtol(c.c_str(), &end, 10);
    if (*end != '\0' || count < 1 || count > 1000000) {
      throw odamot::UsageError("--counts: expected positive integers, got '" + c + "'");
    }
    o.counts.push_back(static_cast<int>(count));
  }
  if (o.counts.empty()) throw odamot::UsageError("--counts: expected at least one count");
  o.step = cl.integerAtLeast("frame-step", 1);
  o.dense_upsampled = cl.choice("dense-upsampled", {"0", "1"}) == "1";
  o.cnn_model = cl.get("cnn-model");
  return o;
}

// The proposals of one method on one dataset.
struct MethodRun {
  std::map<double, std::vector<size_t>> hits{{0.5, {}}, {0.7, {}}};  // IoU -> first hit per truth box
  double seconds = 0;                                                // proposal CPU time, all frames
  double map_seconds = 0;                                            // map CPU time (fhog or cnn), all frames
  size_t boxes = 0;                                                  // proposals, all frames
  bool timed_map = false;
};

MethodRun runMethod(const ProposalParams& params, const std::string& method, const Dataset& d, const RecallOptions& o) {
  ProposalParams p = params;
  p.method = method;
  // Dense windows score the category's DPM root filters on an fhog
  // pyramid with the model's interval, head proposals decode the cnn map;
  // the map is timed separately.
  std::unique_ptr<ProposalGenerator> generator;
  std::unique_ptr<odamot::features::FeatureExtractor> extractor;
  if (method == "dense_windows") {
    const DenseModel model = loadDenseModel(d.dpm_model, d.objects);
    odamot::features::FhogParams fp;
    fp.levels_per_octave = model.interval;
    fp.upsampled_octave = o.dense_upsampled;
    extractor = std::make_unique<odamot::features::FhogExtractor>(fp);
    p.dense_windows.top_k = *std::max_element(o.counts.begin(), o.counts.end());
    generator = createProposalGenerator(p, {model.filters, {}, -1});
  } else if (method == "yolo_heads") {
    odamot::features::CnnParams cp;
    cp.cfg = (o.cnn_model / "yolo-fastest-1.1.cfg").string();
    cp.weights = (o.cnn_model / "yolo-fastest-1.1.weights").string();
    cp.names = (o.cnn_model / "coco.names").string();
    auto cnn = std::make_unique<odamot::features::CnnExtractor>(cp);
    const odamot::features::DarknetModel& model = cnn->pooler().model();
    p.yolo_heads.top_k = *std::max_element(o.counts.begin(), o.counts.end());
    generator = createProposalGenerator(p, {{}, model.heads, model.classIndex(d.coco_class)});
    extractor = std::move(cnn);
  } else {
    generator = createProposalGenerator(p);
  }
  MethodRun run;
  run.timed_map = extractor != nullptr;
  for (const auto& f : d.frames) {
    const cv::Mat image = cv::imread(f.image_path, cv::IMREAD_COLOR);
    if (image.empty()) throw odamot::InputError(f.image_path, 0, "cannot read image");
    odamot::features::FeatureMap map;
    if (extractor) {
      const std::clock_t m0 = std::clock();
      map = extractor->computeMap(image);
      run.map_seconds += static_cast<double>(std::clock() - m0) / CLOCKS_PER_SEC;
    }
    // Process CPU time: one OpenCV thread, so it is the single-core cost
    // whatever else the machine runs.
    const std::clock_t t0 = std::clock();
    const auto proposals = generator->propose({image, extractor ? &map : nullptr, 0});
    run.seconds += static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
    run.boxes += proposals.size();
    for (double t : {0.5, 0.7}) {
      for (const Box& b : f.truth) run.hits[t].push_back(firstHit(b, proposals, t));
    }
  }
  return run;
}

std::string tableHeader(const std::vector<int>& counts) {
  std::ostringstream table;
  table << "| data | objects | frames | boxes | method | CPU/frame | IoU |";
  for (int c : counts) table << " @" << c << " |";
  table << "\n|---|---|---|---|---|---|---|";
  for (size_t i = 0; i < counts.size(); ++i) table << "---|";
  table << "\n";
  return table.str();
}

// One row per IoU threshold: the share of truth boxes hit within the first N proposals.
std::string tableRows(const Dataset& d, const std::string& method, const MethodRun& run,
                      const std::vector<int>& counts) {
  std::ostringstream table;
  for (double t : {0.5, 0.7}) {
    const auto& h = run.hits.at(t);
    char head[256];
    std::snprintf(head, sizeof head, "| %s | %s | %zu | %zu | %s | %.2f s | %.1f |", d.name.c_str(), d.objects.c_str(),
                  d.frames.size(), h.size(), method.c_str(), run.seconds / d.frames.size(), t);
    table << head;
    for (int c : counts) {
      const auto n = std::count_if(h.begin(), h.end(), [&](size_t k) { return k < static_cast<size_t>(c); });
      char cell[32];
      std::snprintf(cell, sizeof cell, " %.3f |", static_cast<double>(n) / h.size());
      table << cell;
    }
    table << "\n";
  }
  return table.str();
}

int run(const RecallOptions& o) {
  cv::setNumThreads(1);
  ProposalParams params;
  if (!o.config_path.empty()) {
    params = ProposalParams::fromConfig(odamot::ConfigSection::loadFile(o.config_path).section("proposals"));
  }
  auto datasets = loadDatasets(o.shared, std::max(1, o.step));
  if (!o.only.empty()) {
    datasets.erase(std::remove_if(datasets.begin(), datasets.end(),
                                  [&](const Dataset& d) {
                                    return std::find(o.only.begin(), o.only.end(), d.key) == o.only.end();
                                  }),
                   datasets.end());
  }
  // The table is printed at the end: ObjectnessBING prints its own timing
  // lines on stdout while it runs.
  std::string table = tableHeader(o.counts);
  for (const auto& method : o.methods) {
    for (const auto& d : datasets) {
      const MethodRun r = runMethod(params, method, d, o);
      table += tableRows(d, method, r, o.counts);
      std::cerr << d.name << " " << method << ": " << r.boxes / std::max<size_t>(1, d.frames.size())
                << " proposals/frame";
      if (r.timed_map) std::cerr << ", map " << r.map_seconds / d.frames.size() << " s CPU/frame";
      std::cerr << "\n";
    }
  }
  std::cout << table;
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return odamot::runTool(commandLineSpec(), argc, argv, parseOptions, run); }
