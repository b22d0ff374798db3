#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/common/command_line.hpp"

namespace odamot {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::ThrowsMessage;

CommandLineSpec trainSpec() {
  CommandLineSpec spec("tool", "tool train [options]", "Trains a thing.");
  spec.repeated("source", "SPEC", "a training source")
      .option("rows", "N", "rows of the grid", "1")
      .option("cols", "N", "columns of the grid", "12")
      .option("lambda", "L", "the regulariser", "1.0")
      .option("out", "FILE", "where the model goes", "x.yaml")
      .option("name", "NAME", "the row label", "", "the output's name")
      .required("gt", "PATH", "ground truth")
      .flag("eval", "also evaluate");
  return spec;
}

CommandLine parse(const CommandLineSpec& spec, std::vector<const char*> args) {
  args.insert(args.begin(), "tool");
  return CommandLine(spec, static_cast<int>(args.size()), args.data(), 1);
}

TEST(CommandLine, ReadsOptionsFlagsRepeatsAndFallbacks) {
  const CommandLine cl =
      parse(trainSpec(), {"--source", "a", "--eval", "--rows", "5", "--source=b", "--lambda", "0.5"});
  EXPECT_EQ(cl.all("source"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(cl.get("source"), "b");
  EXPECT_TRUE(cl.flag("eval"));
  EXPECT_FALSE(cl.help());
  EXPECT_EQ(cl.integer("rows"), 5);
  EXPECT_EQ(cl.real("lambda"), 0.5);
  EXPECT_EQ(cl.integer("cols"), 12);
  EXPECT_FALSE(cl.has("out"));
  EXPECT_EQ(cl.get("out"), "x.yaml");
  EXPECT_EQ(cl.get("name"), "");
  EXPECT_THAT([&] { cl.required("gt"); }, ThrowsMessage<UsageError>(HasSubstr("--gt is required")));
  EXPECT_TRUE(parse(trainSpec(), {"-h"}).help());
  EXPECT_TRUE(parse(trainSpec(), {"--help"}).help());
}

TEST(CommandLine, MistakesNameTheOption) {
  const CommandLineSpec spec = trainSpec();
  EXPECT_THAT(
      [&] {
        parse(spec, {"--colour", "red"});
      },
      ThrowsMessage<UsageError>(HasSubstr("unknown option '--colour'")));
  EXPECT_THAT([&] { parse(spec, {"--colour=red"}); },
              ThrowsMessage<UsageError>(HasSubstr("unknown option '--colour'")));
  EXPECT_THAT([&] { parse(spec, {"--rows"}); }, ThrowsMessage<UsageError>(HasSubstr("--rows needs a value")));
  EXPECT_THAT([&] { parse(spec, {"--eval=yes"}); }, ThrowsMessage<UsageError>(HasSubstr("--eval takes no value")));
  const CommandLine cl = parse(spec, {"--rows", "5x", "--lambda", "tiny", "--cols", "-3"});
  EXPECT_THAT([&] { cl.integer("rows"); },
              ThrowsMessage<UsageError>(HasSubstr("--rows: expected an integer, got '5x'")));
  EXPECT_THAT([&] { cl.real("lambda"); },
              ThrowsMessage<UsageError>(HasSubstr("--lambda: expected a number, got 'tiny'")));
  EXPECT_THAT([&] { cl.integerAtLeast("cols", 1); },
              ThrowsMessage<UsageError>(HasSubstr("--cols: expected an integer >= 1, got '-3'")));
  EXPECT_THAT(
      [&] {
        parse(spec, {"--out", "y"}).choice("out", {"a", "b", "c"});
      },
      ThrowsMessage<UsageError>(HasSubstr("--out: expected a, b or c, got 'y'")));
  EXPECT_THAT([&] { parse(spec, {"stray"}); }, ThrowsMessage<UsageError>(HasSubstr("unexpected argument 'stray'")));
}

TEST(CommandLine, PositionalsOnlyWhereTheSpecTakesThem) {
  CommandLineSpec spec("tool", "tool [options] FILE...");
  spec.positionals("FILE...", "the inputs").flag("all", "every one");
  const CommandLine cl = parse(spec, {"a", "--all", "b"});
  EXPECT_EQ(cl.positional(), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(cl.flag("all"));
}

TEST(CommandLine, AnAliasIsAnotherSpelling) {
  CommandLineSpec spec("tool", "tool");
  spec.option("url", "URL", "the bus").alias("lcm-url", "url");
  EXPECT_EQ(parse(spec, {"--lcm-url", "udpm://a"}).get("url"), "udpm://a");
  EXPECT_EQ(parse(spec, {"--url=udpm://b"}).get("lcm-url"), "udpm://b");
  EXPECT_THAT(spec.usage(), HasSubstr("the bus (also --lcm-url) (default: none)"));
  EXPECT_THROW(spec.alias("x", "colour"), std::logic_error);
}

TEST(CommandLine, AskingForAnUndeclaredOptionIsAProgrammingError) {
  const CommandLine cl = parse(trainSpec(), {});
  EXPECT_THROW(cl.get("colour"), std::logic_error);
  EXPECT_THROW(cl.flag("colour"), std::logic_error);
  CommandLineSpec spec("tool", "tool");
  spec.flag("all", "every one");
  EXPECT_THROW(spec.flag("all", "again"), std::logic_error);
  EXPECT_THROW(spec.flag("help", "mine"), std::logic_error);
}

TEST(CommandLine, HelpListsEveryOptionWithItsDefault) {
  const std::string help = trainSpec().usage();
  EXPECT_THAT(help, HasSubstr("usage: tool train [options]\n"));
  EXPECT_THAT(help, HasSubstr("Trains a thing."));
  EXPECT_THAT(help, HasSubstr("--rows N"));
  EXPECT_THAT(help, HasSubstr("rows of the grid (default: 1)"));
  EXPECT_THAT(help, HasSubstr("(default: x.yaml)"));
  EXPECT_THAT(help, HasSubstr("the row label (default: the output's name)"));
  EXPECT_THAT(help, HasSubstr("ground truth (required)"));
  EXPECT_THAT(help, HasSubstr("a training source (repeatable; default: none)"));
  EXPECT_THAT(help, HasSubstr("--eval "));
  EXPECT_THAT(help, Not(HasSubstr("also evaluate (default")));
  EXPECT_THAT(help, HasSubstr("--help, -h"));
  for (std::size_t start = 0, end; (end = help.find('\n', start)) != std::string::npos; start = end + 1) {
    EXPECT_LE(end - start, 100u) << help.substr(start, end - start);
  }
}

TEST(CommandLine, NumberTextReadsBack) {
  EXPECT_EQ(numberText(0.5), "0.5");
  EXPECT_EQ(numberText(12), "12");
  EXPECT_EQ(numberText(1e-5), "1e-05");
  EXPECT_EQ(std::stod(numberText(0.1 + 0.2)), 0.1 + 0.2);
}

}  // namespace
}  // namespace odamot
