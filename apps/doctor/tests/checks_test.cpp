// odamot-doctor's verdicts and fix lines on given measurements: the machine
// docs/operations.md sets up passes, short buffers and routes fail with the
// exact commands that fix them.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "checks.hpp"

namespace odamot::doctor {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const char* const kNodesUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608";

BufferFacts fastProfileOn(int64_t rmem_max, int64_t rmem_default) {
  // FEATURES of the fast profile at 1242 x 375 (docs/architecture.md §6: 1.88 MB).
  return {1884734, "FEATURES", "a 1242x375 frame", rmem_max, rmem_default, kNodesUrl};
}

TEST(Doctor, TheBufferOfFourLargestMessagesRoundedToAPowerOfTwo) {
  EXPECT_EQ(neededReceiveBuffer(1000), 8 * kMiB);      // never below the nodes' 8 MiB
  EXPECT_EQ(neededReceiveBuffer(1884734), 8 * kMiB);   // fast profile: 7.5 MB
  EXPECT_EQ(neededReceiveBuffer(7570000), 32 * kMiB);  // paper profile: 30.3 MB
  EXPECT_EQ(neededReceiveBuffer(2 * kMiB + 1), 16 * kMiB);
  EXPECT_EQ(urlReceiveBuffer(kNodesUrl), 8388608);
  EXPECT_EQ(urlReceiveBuffer("udpm://239.255.76.67:7667?ttl=0"), 0);
}

TEST(Doctor, TheSysctlSettingsOfTheOperationsGuidePass) {
  const auto findings = checkReceiveBuffers(fastProfileOn(16777216, 8388608));
  ASSERT_EQ(findings.size(), 3u);
  for (const Finding& f : findings) {
    EXPECT_EQ(f.verdict, Verdict::kOk) << f.check << ": " << f.detail;
    EXPECT_TRUE(f.fix.empty());
  }
  EXPECT_EQ(failures(findings), 0);
}

TEST(Doctor, ShortKernelBuffersFailWithTheSysctlLines) {
  // Debian's defaults: rmem_max 4 MiB (this machine), rmem_default 208 KiB.
  const auto findings = checkReceiveBuffers(fastProfileOn(4194304, 212992));
  EXPECT_EQ(findings[0].verdict, Verdict::kFail);
  EXPECT_THAT(findings[0].fix, ElementsAre("sudo sysctl -w net.core.rmem_max=8388608",
                                           "printf 'net.core.rmem_max=8388608\\nnet.core.rmem_default=8388608\\n' | "
                                           "sudo tee /etc/sysctl.d/60-odamot-lcm.conf"));
  EXPECT_EQ(findings[1].verdict, Verdict::kWarn);  // lcm-spy and tools without recv_buf_size
  EXPECT_EQ(findings[1].fix.at(0), "sudo sysctl -w net.core.rmem_default=8388608");
  EXPECT_EQ(findings[2].verdict, Verdict::kOk);  // the URL asks for 8 MiB
  EXPECT_EQ(failures(findings), 1);
  EXPECT_THAT(formatFindings(findings), HasSubstr("  FAIL  rmem_max: net.core.rmem_max is 4 MiB; the largest message "
                                                  "is FEATURES, 1.88 MB (a 1242x375 frame); it needs a receive "
                                                  "buffer of 8 MiB"));
}

TEST(Doctor, TheLargerProfileNeedsMoreAndAUrlThatAsksForIt) {
  BufferFacts paper = fastProfileOn(16777216, 8388608);
  paper.largest_message = 7570000;
  const auto findings = checkReceiveBuffers(paper);
  EXPECT_EQ(findings[0].fix.at(0), "sudo sysctl -w net.core.rmem_max=33554432");
  EXPECT_EQ(findings[2].verdict, Verdict::kFail);
  EXPECT_EQ(findings[2].fix.at(0), "export LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=33554432'");
  BufferFacts no_buffer = fastProfileOn(16777216, 8388608);
  no_buffer.url = "udpm://239.255.76.67:7667?ttl=1";
  const Finding url = checkReceiveBuffers(no_buffer)[2];
  EXPECT_EQ(url.verdict, Verdict::kOk);  // rmem_default is 8 MiB, which is enough here
  no_buffer.rmem_default = 212992;
  EXPECT_EQ(checkReceiveBuffers(no_buffer)[2].fix.at(0),
            "export LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=1&recv_buf_size=8388608'");
}

TEST(Doctor, MulticastFailuresGiveTheRouteForTheUrlsTtl) {
  MulticastFacts f;
  f.url = kNodesUrl;
  f.open_error = "lcm_create failed";
  Finding r = checkMulticast(f);
  EXPECT_EQ(r.verdict, Verdict::kFail);
  EXPECT_THAT(r.fix, ElementsAre("sudo ip route add 224.0.0.0/4 dev lo"));
  f.ttl = 1;
  EXPECT_THAT(checkMulticast(f).fix.at(0), HasSubstr("sudo ip route add 224.0.0.0/4 dev <interface"));
  f.opened = true;
  f.small_arrived = true;
  f.large_bytes = 1884734;
  r = checkMulticast(f);
  EXPECT_EQ(r.verdict, Verdict::kFail);
  EXPECT_THAT(r.detail, HasSubstr("the receive buffer is too small"));
  f.large_arrived = true;
  EXPECT_EQ(checkMulticast(f).verdict, Verdict::kOk);
  EXPECT_EQ(checkMulticast(f).check, "multicast");
}

TEST(Doctor, ADedicatedBusIsCheckedUnderItsChannelsName) {
  MulticastFacts f;
  f.url = "udpm://239.255.76.67:7669?ttl=0";
  f.channel = "FEATURES";
  f.opened = true;
  Finding r = checkMulticast(f);
  EXPECT_EQ(r.check, "multicast FEATURES");
  EXPECT_EQ(r.verdict, Verdict::kFail);
  EXPECT_THAT(r.detail, HasSubstr("udpm://239.255.76.67:7669?ttl=0 (FEATURES's own bus) did not come back"));
  EXPECT_THAT(r.fix,
              ElementsAre("sudo ip route add 224.0.0.0/4 dev lo", "odamot-launch <profile> --dedicated-channels \"\""));
  f.small_arrived = f.large_arrived = true;
  f.large_bytes = 562000;
  r = checkMulticast(f);
  EXPECT_EQ(r.verdict, Verdict::kOk);
  EXPECT_THAT(r.detail, HasSubstr("(FEATURES's own bus) came back"));
}

TEST(Doctor, DiskCoresAndDigests) {
  DiskFacts d{"logs", 0, 40000, 2700000, 10};  // 1.4 GB an hour recorded, 97 GB an hour of everything
  d.free_bytes = 1000000000;
  EXPECT_EQ(checkDisk(d).verdict, Verdict::kFail);
  d.free_bytes = 48600000000;  // half an hour of every channel
  EXPECT_EQ(checkDisk(d).verdict, Verdict::kOk);
  EXPECT_THAT(checkDisk(d).detail, HasSubstr("30 min of every channel fit"));
  d.free_bytes = 100000000000;
  EXPECT_EQ(checkDisk(d).verdict, Verdict::kOk);
  EXPECT_THAT(checkDisk(d).detail, HasSubstr("an hour of every channel fits"));

  EXPECT_EQ(checkCores(2, 1).verdict, Verdict::kWarn);  // 4 stage processes on 2 cores
  EXPECT_EQ(checkCores(4, 1).verdict, Verdict::kOk);
  EXPECT_EQ(checkCores(4, 2).verdict, Verdict::kWarn);

  const std::string a(64, 'a'), b(64, 'b');
  const auto digests = checkDigests({{"m/x/SHA256SUMS", "x.cfg", true, a, a, true},
                                     {"m/x/SHA256SUMS", "x.weights", true, a, b, true},
                                     {"m/y.SHA256SUMS", "y.weights", false, a, "", false}});
  ASSERT_EQ(digests.size(), 2u);
  EXPECT_EQ(digests[0].verdict, Verdict::kFail);
  EXPECT_THAT(digests[0].detail, HasSubstr("x.cfg ok x.weights DIFFERS"));
  EXPECT_THAT(digests[0].fix.at(0), HasSubstr("git checkout -- m/x/"));
  EXPECT_EQ(digests[1].verdict, Verdict::kOk);  // a file kept outside the repository may be absent
}

}  // namespace
}  // namespace odamot::doctor
