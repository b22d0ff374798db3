#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/common/config.hpp"

namespace odamot {
namespace {

using ::testing::HasSubstr;

struct ExampleParams {
  int particles = 100;
  double sigma = 0.05;
  bool enabled = true;
  std::string mode = "odamot";
  std::vector<double> scales{1.0};

  static ExampleParams fromConfig(const ConfigSection& s) {
    ExampleParams p;
    s.read("particles", p.particles, Range<int>{1, 10000});
    s.read("sigma", p.sigma, Range<double>{0.0, 1.0});
    s.read("enabled", p.enabled);
    s.read("mode", p.mode, {"odamot", "cit", "cft"});
    s.read("scales", p.scales);
    s.finish();
    return p;
  }
};

std::string errorOf(const std::string& yaml) {
  try {
    ExampleParams::fromConfig(ConfigSection::loadString(yaml, "test.yaml").section("tracker"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsStayWhenKeysAreAbsent) {
  const auto p = ExampleParams::fromConfig(ConfigSection::loadString("tracker: {}\n").section("tracker"));
  EXPECT_EQ(p.particles, 100);
  EXPECT_DOUBLE_EQ(p.sigma, 0.05);
}

TEST(Config, ReadsValues) {
  const auto p = ExampleParams::fromConfig(
      ConfigSection::loadString("tracker:\n  particles: 50\n  sigma: 0.1\n  enabled: false\n  mode: cit\n"
                                "  scales: [0.5, 2]\n")
          .section("tracker"));
  EXPECT_EQ(p.particles, 50);
  EXPECT_DOUBLE_EQ(p.sigma, 0.1);
  EXPECT_FALSE(p.enabled);
  EXPECT_EQ(p.mode, "cit");
  EXPECT_EQ(p.scales, (std::vector<double>{0.5, 2.0}));
}

TEST(Config, UnknownKeyNamesFileLineAndKey) {
  EXPECT_THAT(errorOf("tracker:\n  particles: 5\n  partcles: 7\n"),
              HasSubstr("test.yaml:3: unknown key 'tracker.partcles'"));
}

// YAML allows a sequence or a mapping as a key; ours are names, so such a
// key is a ConfigError with its line, not yaml-cpp's conversion exception
// (which the yaml_profiles fuzzer reached).
TEST(Config, AKeyThatIsNotANameIsAnError) {
  EXPECT_THAT(errorOf("tracker:\n  particles: 5\n  ? [a, b]\n  : 7\n"),
              HasSubstr("test.yaml:3: a key in 'tracker' is a YAML sequence or mapping; expected a key name"));
  EXPECT_THAT(errorOf("tracker:\n  ? {a: 1}\n  : 7\n"), HasSubstr("test.yaml:2: a key in 'tracker'"));
}

TEST(Config, WrongTypeNamesTheKeyAndWhatWasExpected) {
  EXPECT_THAT(errorOf("tracker:\n  particles: many\n"),
              HasSubstr("test.yaml:2: key 'tracker.particles': expected an integer, got 'many'"));
  EXPECT_THAT(errorOf("tracker:\n  particles: 2.5\n"), HasSubstr("expected an integer"));
  EXPECT_THAT(errorOf("tracker:\n  sigma: [1, 2]\n"), HasSubstr("expected a number, got a list"));
  EXPECT_THAT(errorOf("tracker:\n  scales: [1, x]\n"), HasSubstr("element 1: expected numbers, got 'x'"));
}

TEST(Config, OutOfRangeAndBadChoice) {
  EXPECT_THAT(errorOf("tracker:\n  particles: 0\n"),
              HasSubstr("key 'tracker.particles': value 0 is out of range [1, 10000]"));
  EXPECT_THAT(errorOf("tracker:\n  sigma: .nan\n"), HasSubstr("expected a number, got NaN"));
  EXPECT_THAT(errorOf("tracker:\n  mode: fast\n"), HasSubstr("'fast' is not one of: odamot, cit, cft"));
}

TEST(Config, MissingRequiredKeyAndSection) {
  const auto root = ConfigSection::loadString("tracker:\n  particles: 3\n", "test.yaml");
  int seed = 0;
  try {
    root.section("tracker").readRequired("seed", seed);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("key 'tracker.seed': required key is missing"));
  }
  EXPECT_THROW(root.section("learner"), ConfigError);
  EXPECT_NO_THROW(root.section("learner", true).finish());
}

TEST(Config, FileErrors) {
  EXPECT_THROW(ConfigSection::loadFile("/nonexistent/odamot.yaml"), ConfigError);
  const std::string path = ::testing::TempDir() + "/bad.yaml";
  std::ofstream(path) << "tracker:\n  a: [1, 2\n";
  try {
    ConfigSection::loadFile(path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ":"));
    EXPECT_THAT(e.what(), HasSubstr("invalid YAML"));
  }
  EXPECT_EQ(ConfigSection::loadFile("/dev/null").path(), "");
}

TEST(Config, CommandLineOverridesReplaceAndAddKeys) {
  const std::string path = ::testing::TempDir() + "/over.yaml";
  std::ofstream(path) << "tracker:\n  particles: 5\n  mode: cit\n";
  const auto root = ConfigSection::loadFile(path, {"tracker.particles=7", "tracker.scales=[0.5, 2]", "learner.x=1"});
  const auto p = ExampleParams::fromConfig(root.section("tracker"));
  EXPECT_EQ(p.particles, 7);
  EXPECT_EQ(p.mode, "cit");
  EXPECT_EQ(p.scales, (std::vector<double>{0.5, 2.0}));
  // An overridden key is checked like any other.
  EXPECT_THROW(ExampleParams::fromConfig(ConfigSection::loadFile(path, {"tracker.particles=many"}).section("tracker")),
               ConfigError);
  EXPECT_THROW(ConfigSection::loadFile(path, {"tracker.particles"}), ConfigError);
  EXPECT_THROW(ConfigSection::loadFile(path, {"tracker..particles=3"}), ConfigError);
  EXPECT_THROW(ConfigSection::loadFile(path, {"tracker.particles.n=3"}), ConfigError);
}

TEST(Config, ResolvesPathsRelativeToTheFile) {
  const auto root = ConfigSection::loadString("a: 1\n", "/etc/odamot/x.yaml");
  EXPECT_EQ(root.resolvePath("models/a.xml"), "/etc/odamot/models/a.xml");
  EXPECT_EQ(root.resolvePath("/abs"), "/abs");
}

}  // namespace
}  // namespace odamot
