#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "eyecontact/core/record_writer.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;

std::vector<nlohmann::json> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<nlohmann::json> out;
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(RecordWriter, AppendsOneLinePerRecordFromManyThreads) {
  test_support::TempDir dir;
  const std::string path = dir.path() + "/events.jsonl";
  VirtualClock clock;
  RecordWriter w({path, 4096, 0ms}, clock, Nanos{0});
  w.start();
  constexpr int kThreads = 4, kEach = 500;
  std::vector<std::thread> producers;
  for (int t = 0; t < kThreads; ++t) {
    producers.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) {
        Record r(0.001 * i, "test");
        r.field("thread", t).field("i", i);
        while (!w.submit(r)) std::this_thread::sleep_for(1ms);  // never expected with 4096
      }
    });
  }
  for (auto& p : producers) p.join();
  w.stop();
  const auto lines = read_lines(path);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kThreads * kEach));
  std::vector<int> next(kThreads, 0);
  for (const auto& j : lines) {
    const int t = j["thread"];
    EXPECT_EQ(j["i"].get<int>(), next[t]) << "records of one thread stay in order";
    ++next[t];
  }
  const auto s = w.stats();
  EXPECT_EQ(s.written, static_cast<std::uint64_t>(kThreads * kEach));
  EXPECT_EQ(s.lost(), 0u);
}

TEST(RecordWriter, FastSimulationWaitsForTheWriterInsteadOfLosingRecords) {
  // A tiny queue and a producer far faster than the disk: with wait_when_full (the fast
  // lockstep simulation) every record lands, in order; without it the same burst loses some.
  test_support::TempDir dir;
  auto burst = [&](const std::string& name, bool wait) {
    const std::string path = dir.path() + "/" + name;
    VirtualClock clock;
    RecordWriter w({path, 64, 0ms, 200ms, wait}, clock, Nanos{0});
    w.start();
    for (int i = 0; i < 20000; ++i) {
      Record r(0.001 * i, "test");
      r.field("i", i);
      w.submit(r);
    }
    w.stop(5s);
    return std::make_pair(read_lines(path), w.stats());
  };
  const auto [lines, stats] = burst("wait.jsonl", true);
  ASSERT_EQ(lines.size(), 20000u);
  for (int i = 0; i < 20000; ++i) ASSERT_EQ(lines[static_cast<std::size_t>(i)]["i"].get<int>(), i);
  EXPECT_EQ(stats.lost(), 0u);
  const auto [lossy_lines, lossy] = burst("lossy.jsonl", false);
  EXPECT_GT(lossy.lost_queue_full, 0u) << "the burst did not overrun the queue: the test is void";
  EXPECT_EQ(lossy.written + lossy.lost_queue_full, 20000u);
}

TEST(RecordWriter, IsAppendOnlyAcrossSessions) {
  test_support::TempDir dir;
  const std::string path = dir.path() + "/events.jsonl";
  VirtualClock clock;
  for (int round = 0; round < 2; ++round) {
    RecordWriter w({path, 64, 0ms}, clock, Nanos{0});
    w.start();
    Record r(1.0, "round");
    r.field("n", round);
    EXPECT_TRUE(w.submit(r));
    w.stop();
  }
  const auto lines = read_lines(path);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["n"], 0);
  EXPECT_EQ(lines[1]["n"], 1);
}

TEST(RecordWriter, UnwritableFolderIsAClearError) {
  test_support::TempDir dir;
  // A regular file where the folder should be: not writable even for root.
  const std::string blocker = dir.path() + "/not-a-folder";
  std::ofstream(blocker) << "x";
  VirtualClock clock;
  try {
    RecordWriter w({blocker + "/events.jsonl", 64, 0ms}, clock, Nanos{0});
    FAIL() << "expected RecordError";
  } catch (const RecordError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(blocker + "/events.jsonl"), std::string::npos) << msg;
    EXPECT_NE(msg.find("Not a directory"), std::string::npos) << msg;
  }
}

TEST(RecordWriter, FullDiskIsCountedReportedAndSurvived) {
  // /dev/full accepts open() and fails every write() with ENOSPC, like a full disk.
  if (access("/dev/full", W_OK) != 0) GTEST_SKIP() << "/dev/full not available";
  VirtualClock clock;
  RecordWriter w({"/dev/full", 64, 0ms, 10ms}, clock, Nanos{0});
  w.start();
  int accepted = 0, refused = 0;
  for (int i = 0; i < 200; ++i) {
    Record r(0.0, "x");
    r.field("i", i);
    (w.submit(r) ? accepted : refused)++;
  }
  // The writer has taken a record and failed to write it (it keeps the record and retries).
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  while (w.stats().write_errors == 0 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(1ms);
  ASSERT_GT(w.stats().write_errors, 0u) << "no failed write within 10 s";
  w.stop(50ms);
  const auto s = w.stats();
  EXPECT_EQ(s.written, 0u);
  EXPECT_GT(s.write_errors, 0u);
  EXPECT_EQ(s.last_errno, ENOSPC);
  // Every record is accounted for: refused at the door or counted as unwritten at stop.
  EXPECT_EQ(s.lost_queue_full, static_cast<std::uint64_t>(refused));
  EXPECT_EQ(s.lost_unwritten, static_cast<std::uint64_t>(accepted));
  EXPECT_EQ(s.lost(), 200u);
}

TEST(RecordWriter, OversizedRecordIsCountedAndAnnouncedInTheFile) {
  test_support::TempDir dir;
  const std::string path = dir.path() + "/events.jsonl";
  VirtualClock clock(5s);
  RecordWriter w({path, 64, 0ms}, clock, Nanos{0});
  w.start();
  Record big(0.0, "big");
  for (int i = 0; i < 50; ++i) big.field("k", std::string(100, 'a'));
  EXPECT_FALSE(w.submit(big));
  Record ok(0.5, "ok");
  EXPECT_TRUE(w.submit(ok));
  w.stop();
  const auto lines = read_lines(path);
  ASSERT_EQ(lines.size(), 2u);
  bool announced = false;
  for (const auto& j : lines) {
    if (j["type"] == "record_loss") {
      announced = true;
      EXPECT_EQ(j["too_long"], 1);
      EXPECT_DOUBLE_EQ(j["t"].get<double>(), 5.0);
    }
  }
  EXPECT_TRUE(announced);
  EXPECT_EQ(w.stats().lost_too_long, 1u);
}

TEST(RecordWriter, FileIsReadableWhileWritingUpToTheLastRecord) {
  test_support::TempDir dir;
  const std::string path = dir.path() + "/events.jsonl";
  VirtualClock clock;
  RecordWriter w({path, 64, 1s}, clock, Nanos{0});
  w.start();
  for (int i = 0; i < 10; ++i) {
    Record r(i, "n");
    w.submit(r);
  }
  // Without stop(): a reader (or a crash) sees every record already handed to the kernel.
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  while (w.stats().written < 10 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(5ms);
  EXPECT_EQ(read_lines(path).size(), 10u);
  w.stop();
}

}  // namespace
}  // namespace eyecontact
