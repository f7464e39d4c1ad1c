// Unit tests of rig/monitor/verdict_channel: the pipe on which hil-rig takes the verdict of the
// monitor it started. A report goes whole or not at all, the newest wins, what is not a report
// is counted and never taken, and a writer refuses a descriptor that is not a pipe.
#include "rig/monitor/verdict_channel.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <limits.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string>

namespace hil::rig {
namespace {

using std::chrono::milliseconds;

VerdictReport Sample(std::int64_t t_ns, bool passed) {
  VerdictReport r;
  r.verdict.sample_time_ns = t_ns;
  r.verdict.passed = passed;
  r.verdict.samples = 42;
  std::strncpy(r.verdict.scenario,
               "s\xc3\xbc"
               "d",
               sizeof r.verdict.scenario - 1);
  r.verdict.criteria_count = 1;
  std::strncpy(r.verdict.criteria[0].name, "final_depth_error_m", sizeof r.verdict.criteria[0].name - 1);
  r.verdict.criteria[0].value = 0.25;
  r.verdict.criteria[0].limit = 0.5;
  r.verdict.criteria[0].evaluated = true;
  r.verdict.criteria[0].passed = passed;
  return r;
}

TEST(VerdictChannel, AReportRoundTripsWithinOneAtomicPipeWrite) {
  VerdictReport r = Sample(60'000'000'000, true);
  r.output_errors = {"recording: cannot write 'x': No space left on device"};
  r.foreign_verdicts = 3;
  const std::string line = EncodeVerdictReport(r);
  EXPECT_LE(line.size(), static_cast<std::size_t>(PIPE_BUF));
  ASSERT_EQ(line.back(), '\n');
  const auto back = DecodeVerdictReport(line.substr(0, line.size() - 1));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->verdict.sample_time_ns, 60'000'000'000);
  EXPECT_TRUE(back->verdict.passed);
  EXPECT_STREQ(back->verdict.scenario, r.verdict.scenario);
  EXPECT_EQ(back->verdict.criteria_count, 1u);
  EXPECT_EQ(back->output_errors, r.output_errors);
  EXPECT_EQ(back->foreign_verdicts, 3u);
}

TEST(VerdictChannel, LongOutputErrorsStayWithinOneAtomicWrite) {
  VerdictReport r = Sample(1, false);
  r.output_errors.assign(10, std::string(1000, 'e'));
  const std::string line = EncodeVerdictReport(r);
  EXPECT_LE(line.size(), static_cast<std::size_t>(PIPE_BUF));
  const auto back = DecodeVerdictReport(line.substr(0, line.size() - 1));
  ASSERT_TRUE(back);
  EXPECT_FALSE(back->output_errors.empty()) << "the failure must still be told";
  EXPECT_LE(back->output_errors.size(), kMaxOutputErrors);
}

TEST(VerdictChannel, WhatIsNotAReportIsRefused) {
  for (const std::string& bad :
       {std::string(""), std::string("passed"), std::string("{}"), std::string("{\"verdict\": 1}"),
        std::string("{\"verdict\": {\"passed\": true}, \"output_errors\": [], \"foreign_verdicts\": 0}"),
        std::string("[1, 2]"), std::string("{\"verdict\": null, \"output_errors\": 5, \"foreign_verdicts\": -1}")})
    EXPECT_FALSE(DecodeVerdictReport(bad)) << bad;
  // A verdict with a NaN where dds::Validate wants a finite number is not taken either.
  std::string line = EncodeVerdictReport(Sample(1, true));
  const auto at = line.find("\"final_depth_error_m\":");
  ASSERT_NE(at, std::string::npos);
  line.replace(line.find(':', at) + 1, line.find(',', at) - line.find(':', at) - 1, "\"x\"");
  EXPECT_FALSE(DecodeVerdictReport(line.substr(0, line.size() - 1)));
}

TEST(VerdictChannel, TheReaderTakesTheNewestReportAndCountsGarbage) {
  VerdictChannelReader reader;
  const int fd = ::dup(reader.write_fd());
  reader.CloseWriteEnd();
  {
    VerdictChannelWriter writer(fd);  // owns fd now
    writer.Offer(Sample(1'000'000'000, false), milliseconds(0));
    EXPECT_EQ(writer.sent(), 1u);
    // Within the interval: kept, not sent; the next Poll after it sends the newest.
    writer.Offer(Sample(2'000'000'000, false), milliseconds(10));
    writer.Offer(Sample(3'000'000'000, true), milliseconds(20));
    EXPECT_EQ(writer.sent(), 1u);
    writer.Poll(milliseconds(20) + kVerdictSendInterval);
    EXPECT_EQ(writer.sent(), 2u);
    ASSERT_TRUE(reader.Poll());
    EXPECT_EQ(reader.latest()->verdict.sample_time_ns, 3'000'000'000);
    EXPECT_TRUE(reader.latest()->verdict.passed);
    // A line that is no report (written into the same pipe) is counted and the newest stays.
    ASSERT_EQ(::write(fd, "not a report\n", 13), 13);
    EXPECT_FALSE(reader.Poll());
    EXPECT_EQ(reader.malformed(), 1u);
    EXPECT_EQ(reader.latest()->verdict.sample_time_ns, 3'000'000'000);
    writer.Offer(Sample(4'000'000'000, false), milliseconds(1000));
    EXPECT_TRUE(writer.Finish(milliseconds(100)));
  }
  ASSERT_TRUE(reader.Poll());
  EXPECT_EQ(reader.latest()->verdict.sample_time_ns, 4'000'000'000);
}

TEST(VerdictChannel, AFullPipeNeverBlocksTheMonitorAndTheNewestGoesOnceThereIsRoom) {
  VerdictChannelReader reader;
  const int fd = ::dup(reader.write_fd());
  reader.CloseWriteEnd();
  VerdictChannelWriter writer(fd);
  // Fill the pipe: the writer's end is non-blocking, so Offer returns at once.
  const std::string filler(PIPE_BUF, '\n');
  while (::write(fd, filler.data(), filler.size()) > 0) {
  }
  writer.Offer(Sample(5'000'000'000, true), milliseconds(0));
  EXPECT_EQ(writer.sent(), 0u);
  EXPECT_EQ(writer.errors(), 0u);
  EXPECT_FALSE(writer.Finish(milliseconds(20)));  // no room within the timeout
  reader.Poll();                                  // drains (empty lines are garbage)
  EXPECT_TRUE(writer.Finish(milliseconds(1000)));
  ASSERT_TRUE(reader.Poll());
  EXPECT_EQ(reader.latest()->verdict.sample_time_ns, 5'000'000'000);
}

TEST(VerdictChannel, TheWriterRefusesADescriptorThatIsNotAPipe) {
  const int fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  EXPECT_THROW(VerdictChannelWriter w(fd), std::invalid_argument);
  ::close(fd);
  EXPECT_THROW(VerdictChannelWriter w(987), std::invalid_argument);
}

}  // namespace
}  // namespace hil::rig
