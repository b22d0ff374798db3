#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/common/command_line.hpp"

namespace odamot {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(CommandLine, ReadsOptionsFlagsAndRepeats) {
  const char* argv[] = {"tool", "train", "--source", "a", "--eval", "--rows", "5", "--source", "b", "--lambda", "0.5"};
  const CommandLine cl(11, argv, 2, {"source", "rows", "lambda", "out"}, {"eval"});
  EXPECT_EQ(cl.all("source"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(cl.get("source"), "b");
  EXPECT_TRUE(cl.flag("eval"));
  EXPECT_EQ(cl.integer("rows", 1), 5);
  EXPECT_EQ(cl.real("lambda", 1.0), 0.5);
  EXPECT_EQ(cl.integer("cols", 12), 12);
  EXPECT_EQ(cl.get("out", "x.yaml"), "x.yaml");
  EXPECT_THAT([&] { cl.required("out"); }, ThrowsMessage<std::invalid_argument>(HasSubstr("--out is required")));
}

TEST(CommandLine, MistakesNameTheOption) {
  const char* unknown[] = {"tool", "--colour", "red"};
  EXPECT_THAT([&] { CommandLine(3, unknown, 1, {"color"}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown option '--colour'")));
  const char* missing[] = {"tool", "--rows"};
  EXPECT_THAT([&] { CommandLine(2, missing, 1, {"rows"}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("--rows needs a value")));
  const char* bad[] = {"tool", "--rows", "5x", "--lambda", "tiny"};
  const CommandLine cl(5, bad, 1, {"rows", "lambda"});
  EXPECT_THAT([&] { cl.integer("rows", 0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("--rows: expected an integer, got '5x'")));
  EXPECT_THAT([&] { cl.real("lambda", 0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("--lambda: expected a number, got 'tiny'")));
  const char* word[] = {"tool", "stray"};
  EXPECT_THROW(CommandLine(2, word, 1, {}), std::invalid_argument);
  EXPECT_EQ(CommandLine(2, word, 1, {}, {}, true).positional(), (std::vector<std::string>{"stray"}));
}

}  // namespace
}  // namespace odamot
