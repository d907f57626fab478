#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "eyecontact/runtime/systemd_notify.hpp"
#include "test_support/notify_socket.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;

TEST(SystemdNotifier, DisabledWithoutNotifySocket) {
  unsetenv("NOTIFY_SOCKET");
  SystemdNotifier n;
  EXPECT_FALSE(n.enabled());
  n.ready();  // harmless no-op
  n.watchdog_if_due(0s);
  EXPECT_EQ(n.watchdog_pings(), 0u);
}

TEST(SystemdNotifier, SendsReadyAndPacesWatchdogPingsAtHalfTheTimeout) {
  test_support::NotifySocket sock;
  setenv("NOTIFY_SOCKET", sock.path().c_str(), 1);
  setenv("WATCHDOG_USEC", "200000", 1);
  unsetenv("WATCHDOG_PID");
  SystemdNotifier n;
  unsetenv("NOTIFY_SOCKET");
  unsetenv("WATCHDOG_USEC");
  ASSERT_TRUE(n.enabled());
  ASSERT_TRUE(n.watchdog_timeout().has_value());
  EXPECT_EQ(*n.watchdog_timeout(), 200ms);

  n.ready();
  n.watchdog_if_due(1s);
  n.watchdog_if_due(1s + 50ms);   // too soon: no ping
  n.watchdog_if_due(1s + 100ms);  // half the timeout later: ping
  n.stopping();
  const auto msgs = sock.read_all(200ms);
  EXPECT_EQ(msgs, (std::vector<std::string>{"READY=1", "WATCHDOG=1", "WATCHDOG=1", "STOPPING=1"}));
  EXPECT_EQ(n.watchdog_pings(), 2u);
}

}  // namespace
}  // namespace eyecontact
