// The operator log in the fast simulation: a small queue that waits when full, so a burst loses
// no line (the real-time daemon's queue loses the oldest instead of ever blocking).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "eyecontact/core/logging.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact {
namespace {

TEST(Logging, LockstepLogWaitsInsteadOfLosingLines) {
  test_support::TempDir dir;
  const std::string path = dir.path() + "/operator.log";
  constexpr int kLines = 20000;  // far more than the lockstep queue's 1024
  // The stderr sink gets every line too: silenced for the burst.
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  ASSERT_GE(saved, 0);
  ASSERT_GE(null, 0);
  ::dup2(null, STDERR_FILENO);
  logging::init({"info", "", path, /*lockstep=*/true});
  {
    const auto log = logging::get("core");
    for (int i = 0; i < kLines; ++i) log->info("line {}", i);
  }
  logging::shutdown();
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  ::close(null);
  std::ifstream in(path);
  std::string line;
  int next = 0;
  while (std::getline(in, line)) {
    const auto at = line.find("line ");
    if (at == std::string::npos) continue;
    ASSERT_EQ(line.substr(at + 5), std::to_string(next)) << "a line lost or out of order";
    ++next;
  }
  EXPECT_EQ(next, kLines);
}

}  // namespace
}  // namespace eyecontact
