#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <optional>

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

// The write-like system calls this process has made so far (/proc/self/io `syscw`), or nullopt
// where the kernel does not say.
std::optional<std::uint64_t> write_syscalls() {
  std::ifstream in("/proc/self/io");
  std::string key;
  std::uint64_t value = 0;
  while (in >> key >> value)
    if (key == "syscw:") return value;
  return std::nullopt;
}

// The file's bytes; each line must be a whole record (no torn line at the end).
std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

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

// After 200 submits to /dev/full and stop(): nothing written, ENOSPC reported, and every record
// accounted for, refused at the door or counted as unwritten at stop.
void expect_all_lost_to_a_full_disk(const RecordWriter::Stats& s, int accepted, int refused) {
  EXPECT_EQ(s.written, 0u);
  EXPECT_EQ(s.last_errno, ENOSPC);
  EXPECT_EQ(s.lost_queue_full, static_cast<std::uint64_t>(refused));
  EXPECT_EQ(s.lost_unwritten, static_cast<std::uint64_t>(accepted));
  EXPECT_EQ(s.lost(), 200u);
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
  EXPECT_GT(w.stats().write_errors, 0u);
  expect_all_lost_to_a_full_disk(w.stats(), accepted, refused);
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

// ----- batched writing (the fast lockstep simulation) ---------------------------------------

TEST(RecordWriter, BatchedWritesWholeRecordsInOrderWithOneWritePerBatch) {
  test_support::TempDir dir;
  const std::string path = dir.path() + "/events.jsonl";
  VirtualClock clock;
  constexpr std::size_t kBatch = 8192;
  constexpr int kRecords = 3000;
  RecordWriter w({path, 4096, 1s, 200ms, true, kBatch}, clock, Nanos{0});
  ASSERT_TRUE(w.batched());
  w.start();
  const std::optional<std::uint64_t> before = write_syscalls();
  std::size_t bytes = 0, last_size = 0;
  int growths = 0;
  for (int i = 0; i < kRecords; ++i) {
    Record r(0.001 * i, "test");
    r.field("i", i).field("pad", "some text to make the line longer");
    bytes += r.line().size();
    ASSERT_TRUE(w.submit(r));
    const std::size_t size = static_cast<std::size_t>(std::filesystem::file_size(path));
    if (size != last_size) {
      ++growths;
      // The file grows by whole records only, and never lags more than one batch behind.
      const std::string text = read_file(path);
      ASSERT_EQ(text.back(), '\n') << "a torn record after " << i << " submits";
      last_size = size;
    }
    ASSERT_LE(bytes - size, kBatch) << "more than one batch unwritten";
  }
  const std::optional<std::uint64_t> after = write_syscalls();
  const std::size_t batches = bytes / kBatch + 1;
  EXPECT_GE(growths, static_cast<int>(bytes / kBatch) - 1) << "the batches were not flushed when full";
  EXPECT_LE(static_cast<std::size_t>(growths), batches);
  if (before && after) {
    // One write() per batch: ≈ 30 for 3000 records, where the threaded writer makes 3000 (plus
    // a doorbell write each). The count is the process's: under AddressSanitizer its runtime
    // writes a few times of its own (11 more were seen), so the bound leaves room for that and
    // still tells batches from one write per record.
    EXPECT_LE(*after - *before, 2 * batches) << "write syscalls for " << kRecords << " records";
  }
  EXPECT_LT(w.stats().written, static_cast<std::uint64_t>(kRecords)) << "the last batch waits";
  w.stop();
  const auto lines = read_lines(path);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kRecords));
  for (int i = 0; i < kRecords; ++i) ASSERT_EQ(lines[static_cast<std::size_t>(i)]["i"].get<int>(), i);
  EXPECT_EQ(w.stats().written, static_cast<std::uint64_t>(kRecords));
  EXPECT_EQ(w.stats().lost(), 0u);
}

TEST(RecordWriter, ThreadedWriterWritesEachRecordAtOnce) {
  // The real-time writer's promise, beside the batched one: every record is in the file soon
  // after submit(), one write() each.
  test_support::TempDir dir;
  const std::string path = dir.path() + "/events.jsonl";
  VirtualClock clock;
  RecordWriter w({path, 4096, 1s}, clock, Nanos{0});
  ASSERT_FALSE(w.batched());
  w.start();
  const std::optional<std::uint64_t> before = write_syscalls();
  for (int i = 0; i < 100; ++i) {
    Record r(0.001 * i, "test");
    r.field("i", i);
    ASSERT_TRUE(w.submit(r));
  }
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  while (w.stats().written < 100 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(1ms);
  ASSERT_EQ(read_lines(path).size(), 100u);
  const std::optional<std::uint64_t> after = write_syscalls();
  if (before && after) {
    EXPECT_GE(*after - *before, 100u);
  }
  w.stop();
}

TEST(RecordWriter, BatchedFlushWritesWhatIsBatched) {
  test_support::TempDir dir;
  const std::string path = dir.path() + "/events.jsonl";
  VirtualClock clock;
  RecordWriter w({path, 64, 1s, 200ms, true, RecordWriter::kLockstepBatchBytes}, clock, Nanos{0});
  for (int i = 0; i < 10; ++i) {
    Record r(i, "n");
    r.field("i", i);
    ASSERT_TRUE(w.submit(r));
  }
  EXPECT_EQ(read_lines(path).size(), 0u) << "10 small records fill no batch";
  w.flush();
  const auto lines = read_lines(path);
  ASSERT_EQ(lines.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(lines[static_cast<std::size_t>(i)]["i"].get<int>(), i);
  EXPECT_EQ(w.stats().written, 10u);
  w.stop();
  Record late(11, "late");
  EXPECT_FALSE(w.submit(late)) << "a stopped writer takes no record";
  EXPECT_EQ(read_lines(path).size(), 10u);
}

TEST(RecordWriter, BatchedCrashLosesAtMostTheUnflushedBatch) {
  // A forked writer killed mid-session (SIGKILL: no destructor, no flush): the file holds a
  // prefix of its records, each whole, in order, short of at most one batch.
  test_support::TempDir dir;
  const std::string path = dir.path() + "/events.jsonl";
  constexpr std::size_t kBatch = 8192;
  constexpr int kRecords = 1000;
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    VirtualClock clock;
    RecordWriter w({path, 64, 1s, 200ms, true, kBatch}, clock, Nanos{0});
    for (int i = 0; i < kRecords; ++i) {
      Record r(0.001 * i, "test");
      r.field("i", i).field("pad", "some text to make the line longer");
      w.submit(r);
    }
    ::raise(SIGKILL);
    ::_exit(1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  const std::string text = read_file(path);
  ASSERT_FALSE(text.empty()) << "1000 records fill several batches";
  EXPECT_EQ(text.back(), '\n') << "a torn record";
  const auto lines = read_lines(path);
  ASSERT_LT(lines.size(), static_cast<std::size_t>(kRecords)) << "the last batch was not lost";
  for (std::size_t i = 0; i < lines.size(); ++i) ASSERT_EQ(lines[i]["i"].get<std::size_t>(), i);
  // What is missing is less than one batch: the records after the file's last are that batch.
  std::size_t missing_bytes = 0;
  for (int i = static_cast<int>(lines.size()); i < kRecords; ++i) {
    Record r(0.001 * i, "test");
    r.field("i", i).field("pad", "some text to make the line longer");
    missing_bytes += r.line().size();
  }
  EXPECT_LE(missing_bytes, kBatch);
}

TEST(RecordWriter, BatchedFullDiskIsCountedAndSurvived) {
  if (access("/dev/full", W_OK) != 0) GTEST_SKIP() << "/dev/full not available";
  VirtualClock clock;
  RecordWriter w({"/dev/full", 64, 0ms, 10ms, true, 4096}, clock, Nanos{0});
  int accepted = 0, refused = 0;
  for (int i = 0; i < 200; ++i) {
    Record r(0.0, "x");
    r.field("i", i).field("pad", "some text to make the line longer");
    (w.submit(r) ? accepted : refused)++;
  }
  EXPECT_GT(accepted, 0);
  EXPECT_GT(refused, 0) << "the batch never filled: the test is void";
  w.stop(50ms);
  EXPECT_GT(w.stats().write_errors, 1u) << "the stop retried the batch";
  expect_all_lost_to_a_full_disk(w.stats(), accepted, refused);
}

TEST(RecordWriter, BatchedOversizedRecordIsAnnouncedInTheFile) {
  test_support::TempDir dir;
  const std::string path = dir.path() + "/events.jsonl";
  VirtualClock clock(5s);
  RecordWriter w({path, 64, 0ms, 200ms, true, 4096}, clock, Nanos{0});
  Record ok(0.25, "ok");
  EXPECT_TRUE(w.submit(ok));
  Record big(0.0, "big");
  for (int i = 0; i < 50; ++i) big.field("k", std::string(100, 'a'));
  EXPECT_FALSE(w.submit(big));
  Record ok2(0.5, "ok");
  EXPECT_TRUE(w.submit(ok2));
  w.stop();
  const auto lines = read_lines(path);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]["type"], "ok");
  EXPECT_EQ(lines[1]["type"], "ok");
  EXPECT_EQ(lines[2]["type"], "record_loss");
  EXPECT_EQ(lines[2]["too_long"], 1);
  EXPECT_EQ(w.stats().lost_too_long, 1u);
}

}  // namespace
}  // namespace eyecontact
