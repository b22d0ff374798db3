#include "benchmark.hpp"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "odamot/common/error.hpp"
#include "odamot/eval/dataset.hpp"
#include "odamot/eval/result_files.hpp"
#include "odamot_test/files.hpp"

namespace odamot::tools {
namespace {

namespace fs = std::filesystem;

void writeImages(const fs::path& dir, int first, int count) {
  fs::create_directories(dir);
  const cv::Mat image(8, 8, CV_8UC3, cv::Scalar(1, 2, 3));
  for (int i = first; i < first + count; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    cv::imwrite((dir / name).string(), image);
  }
}

// A MOTChallenge sequence with two people in two frames.
fs::path motSequence(const fs::path& dir) {
  writeImages(dir / "img1", 1, 2);
  testing::writeText(dir / "gt" / "gt.txt",
                     "1,1,10,10,20,40,1,-1,-1,-1\n1,2,60,10,20,40,1,-1,-1,-1\n"
                     "2,1,12,10,20,40,1,-1,-1,-1\n2,2,62,10,20,40,1,-1,-1,-1\n");
  return dir;
}

TEST(FindSequences, KittiSplitFolderGivesEverySequenceWithImagesAndLabels) {
  const fs::path root = testing::freshDir() / "training";
  writeImages(root / "image_02" / "0003", 0, 2);
  writeImages(root / "image_02" / "0001", 0, 2);
  writeImages(root / "image_02" / "0005", 0, 2);  // no labels: not a benchmark sequence
  testing::writeText(root / "label_02" / "0001.txt", "");
  testing::writeText(root / "label_02" / "0003.txt", "");
  const auto found = findSequences(root.string());
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].name, "0001");
  EXPECT_EQ(found[1].name, "0003");
  EXPECT_EQ(found[1].kind, io::SourceKind::kKitti);
  EXPECT_EQ(fs::path(found[1].ground_truth), root / "label_02" / "0003.txt");
  // One sequence folder gives that sequence.
  const auto one = findSequences((root / "image_02" / "0003").string());
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].name, "0003");
}

TEST(FindSequences, MotSequenceAndFolderOfMotSequences) {
  const fs::path root = testing::freshDir() / "train";
  motSequence(root / "B-02");
  motSequence(root / "A-01");
  const auto all = findSequences(root.string());
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].name, "A-01");
  EXPECT_EQ(all[1].name, "B-02");
  EXPECT_EQ(all[0].kind, io::SourceKind::kMot);
  EXPECT_EQ(fs::path(all[0].ground_truth), root / "A-01" / "gt" / "gt.txt");
  const auto one = findSequences((root / "B-02").string());
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].name, "B-02");
}

TEST(FindSequences, ErrorsNameThePathAndWhatWasExpected) {
  const fs::path root = testing::freshDir();
  writeImages(root / "nogt" / "img1", 1, 2);
  try {
    findSequences((root / "nogt").string());
    FAIL() << "a MOT sequence without gt/gt.txt was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gt.txt"), std::string::npos) << e.what();
  }
  writeImages(root / "kitti" / "image_02" / "0002", 0, 2);
  try {
    findSequences((root / "kitti" / "image_02" / "0002").string());
    FAIL() << "a KITTI sequence without labels was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("label_02"), std::string::npos) << e.what();
  }
  fs::create_directories(root / "empty");
  EXPECT_THROW(findSequences((root / "empty").string()), InputError);
  EXPECT_THROW(findSequences((root / "missing").string()), InputError);
  EXPECT_THROW(findSharedSequences((root / "empty").string()), InputError);
}

TEST(BenchmarkOutput, RecordsHoldTheEvaluatorsJsonAndTheTableItsFigures) {
  const fs::path dir = testing::freshDir();
  const fs::path seq = motSequence(dir / "SEQ-01");
  // One person found in both frames, the other in the first only, plus a false box.
  const std::string results = testing::writeText(dir / "SEQ-01.txt",
                                                 "1,5,10,10,20,40,1,-1,-1,-1\n1,6,60,10,20,40,1,-1,-1,-1\n"
                                                 "2,5,12,10,20,40,1,-1,-1,-1\n2,7,200,100,20,40,1,-1,-1,-1\n");
  const auto set = eval::findGroundTruth((seq / "gt" / "gt.txt").string(), eval::FileFormat::Mot, "", {});
  std::vector<std::string> warnings;
  BenchmarkRecord r;
  r.profile = "fast";
  r.config = "config/fast.yaml";
  r.sequence = findSequences(seq.string()).front();
  r.mode = "sort";
  r.results = results;
  r.frames = 2;
  r.seconds = 0.5;
  r.scores = eval::scoreResultFiles(set, results, {"sort", eval::KittiClass::Pedestrian, -1}, warnings);

  BenchmarkRun run;
  run.records = {r, r};
  run.records[1].mode = "cit";
  const std::string json = benchmarkJson(run);
  // The evaluator's JSON appears whole (re-indented) in each record.
  std::string expected = eval::toJson(r.scores);
  std::string first_line = expected.substr(0, expected.find('\n'));
  EXPECT_NE(json.find("\"evaluation\": " + first_line), std::string::npos) << json;
  EXPECT_NE(json.find("\"frames_per_second\": 4"), std::string::npos) << json;
  EXPECT_NE(json.find("\"rules\": \"mot15\""), std::string::npos) << json;

  const std::string table = benchmarkTable(run.records);
  // MOTA = 1 - (FN 1 + FP 1 + IDS 0) / 4 = 50 %, recall 3/4, precision 3/4.
  EXPECT_NE(table.find("| fast    | SEQ-01   | mot15 | sort |  50.00 |"), std::string::npos) << table;
  EXPECT_NE(table.find("75.00 |  75.00 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| cit  |"), std::string::npos) << table;
  EXPECT_NE(table.find("4.00 |"), std::string::npos) << table;
}

}  // namespace
}  // namespace odamot::tools
