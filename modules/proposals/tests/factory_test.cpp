#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/proposals/factory.hpp"

namespace odamot::proposals {
namespace {

using ::testing::HasSubstr;

ProposalParams load(const std::string& yaml) {
  return ProposalParams::fromConfig(ConfigSection::loadString(yaml, "profile.yaml").section("proposals"));
}

TEST(ProposalFactory, ReadsTheMethodAndItsSection) {
  const auto p = load("proposals:\n  method: dense_windows\n  dense_windows:\n    top_k: 300\n");
  EXPECT_EQ(p.method, "dense_windows");
  EXPECT_EQ(p.dense_windows.top_k, 300);
  EXPECT_EQ(p.edge_boxes.count, 4000);  // defaults stay
  const features::GridFilter filter{{1, 1}, std::vector<float>(32, 1.f), 0};
  EXPECT_EQ(createProposalGenerator(p, {{filter}, {}, -1})->method(), "dense_windows");
  EXPECT_EQ(createProposalGenerator(load("proposals: {}\n"))->method(), "edge_boxes");
}

TEST(ProposalFactory, RejectsUnknownMethodsKeysAndMissingFilters) {
  EXPECT_THAT([] { load("proposals:\n  method: selective_search\n"); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("'selective_search' is not one of")));
  EXPECT_THAT(
      [] { load("proposals:\n  edge_boxes:\n    cout: 4\n"); },
      ::testing::ThrowsMessage<ConfigError>(HasSubstr("profile.yaml:3: unknown key 'proposals.edge_boxes.cout'")));
  EXPECT_THROW(createProposalGenerator(load("proposals:\n  method: dense_windows\n")), std::invalid_argument);
  EXPECT_THROW(createProposalGenerator(load("proposals:\n  method: yolo_heads\n")), std::invalid_argument);
  EXPECT_EQ(load("proposals:\n  method: yolo_heads\n  yolo_heads:\n    top_k: 200\n").yolo_heads.top_k, 200);
}

}  // namespace
}  // namespace odamot::proposals
