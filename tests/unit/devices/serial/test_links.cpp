// The transports over real pseudo-terminals and loopback TCP: bytes both ways, timeouts, what a
// driver sees when the device is unplugged and plugged back, and one owner per port and per
// emulator link.

#include <gtest/gtest.h>

#include <sys/file.h>
#include <sys/socket.h>
#include <netinet/in.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "eyecontact/devices/serial/link.hpp"
#include "eyecontact/devices/serial/pty.hpp"
#include "test_support/temp_dir.hpp"
#include "test_support/refused_connect.hpp"

namespace eyecontact::serial {
namespace {

using namespace std::chrono_literals;

std::string read_exactly(Link& link, std::size_t n, std::chrono::milliseconds timeout) {
  std::string got;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  char buf[256];
  while (got.size() < n && std::chrono::steady_clock::now() < deadline) {
    auto r = link.read(buf, 50ms);
    if (r.status == ReadStatus::kData) got.append(buf, r.n);
  }
  return got;
}

std::string read_device(PtyDevice& dev, std::size_t n) {
  std::string got;
  char buf[256];
  for (int i = 0; i < 40 && got.size() < n; ++i) {
    const std::size_t k = dev.read(buf, 50ms);
    got.append(buf, k);
  }
  return got;
}

TEST(PtyDevice, SerialLinkTalksThroughTheSymlinkBothWaysRawBytes) {
  test_support::TempDir dir;
  const std::string path = dir.path() + "/laser";
  PtyDevice dev(path);
  EXPECT_TRUE(std::filesystem::is_symlink(path));
  auto link = make_serial_link(path, 115200);
  ASSERT_TRUE(link->open()) << link->error();
  EXPECT_NE(link->describe().find("115200"), std::string::npos);
  // CR, LF and control bytes must pass untouched (raw mode on both sides).
  const std::string request = "MD0044072501000\r\n\x03\x7f";
  ASSERT_TRUE(link->write(request, 1s)) << link->error();
  EXPECT_EQ(read_device(dev, request.size()), request);
  const std::string reply = "MD0044072501000\n00P\n\n";
  dev.write(reply);
  EXPECT_EQ(read_exactly(*link, reply.size(), 2s), reply);
}

TEST(PtyDevice, ReadTimesOutQuietlyWhenTheDeviceSaysNothing) {
  test_support::TempDir dir;
  PtyDevice dev(dir.path() + "/ptu");
  auto link = make_serial_link(dir.path() + "/ptu", 9600);
  ASSERT_TRUE(link->open());
  char buf[16];
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = link->read(buf, 100ms);
  const auto took = std::chrono::steady_clock::now() - t0;
  EXPECT_EQ(r.status, ReadStatus::kTimeout);
  EXPECT_GE(took, 90ms);
  EXPECT_LT(took, 1s);
}

TEST(PtyDevice, UnplugIsSeenByTheDriverAndReplugCanBeReopened) {
  test_support::TempDir dir;
  const std::string path = dir.path() + "/laser";
  PtyDevice dev(path);
  auto link = make_serial_link(path, 19200);
  ASSERT_TRUE(link->open());
  dev.unplug();
  EXPECT_FALSE(std::filesystem::exists(path));
  char buf[16];
  ReadResult r;
  for (int i = 0; i < 20; ++i) {
    r = link->read(buf, 50ms);
    if (r.status != ReadStatus::kTimeout) break;
  }
  EXPECT_TRUE(r.status == ReadStatus::kClosed || r.status == ReadStatus::kError);
  link->close();
  EXPECT_FALSE(link->open());  // ENOENT while unplugged
  EXPECT_NE(link->error().find("No such file"), std::string::npos) << link->error();
  dev.replug();
  ASSERT_TRUE(link->open()) << link->error();
  ASSERT_TRUE(link->write("QT\n", 1s));
  EXPECT_EQ(read_device(dev, 3), "QT\n");
}

TEST(PtyDevice, RefusesToReplaceARegularFile) {
  test_support::TempDir dir;
  const std::string path = dir.path() + "/not-a-link";
  { std::FILE* f = std::fopen(path.c_str(), "w"); std::fclose(f); }
  EXPECT_THROW(PtyDevice dev(path), std::runtime_error);
  EXPECT_TRUE(std::filesystem::is_regular_file(path));
}

TEST(SerialLink, ASecondOpenOfTheSamePortIsBusyAndNamesTheHolder) {
  test_support::TempDir dir;
  const std::string path = dir.path() + "/laser";
  PtyDevice dev(path);
  auto first = make_serial_link(path, 19200);
  auto second = make_serial_link(path, 19200);
  ASSERT_TRUE(first->open()) << first->error();
  EXPECT_FALSE(first->busy());
  EXPECT_EQ(lock_holder_pid(path), ::getpid());
  EXPECT_FALSE(second->open());
  EXPECT_TRUE(second->busy());
  EXPECT_FALSE(second->is_open());
  const std::string& why = second->error();
  EXPECT_NE(why.find(path), std::string::npos) << why;
  EXPECT_NE(why.find("busy"), std::string::npos) << why;
  EXPECT_NE(why.find("PID " + std::to_string(::getpid())), std::string::npos) << why;
  // The owner's line is untouched by the refused open.
  ASSERT_TRUE(first->write("VV\n", 1s));
  EXPECT_EQ(read_device(dev, 3), "VV\n");
  // Reopening (a driver's reconnect) keeps it ours; once the owner lets go, the port is free.
  ASSERT_TRUE(first->open()) << first->error();
  EXPECT_FALSE(second->open());
  first->close();
  EXPECT_EQ(lock_holder_pid(path), 0);
  ASSERT_TRUE(second->open()) << second->error();
  EXPECT_FALSE(second->busy());
  EXPECT_TRUE(second->error().empty());
}

TEST(SerialLink, ALockTakenByAnotherProgramMakesThePortBusy) {
  // Any flock(2) holder counts, not only another SerialLink: here a child process holds it.
  test_support::TempDir dir;
  const std::string path = dir.path() + "/ptu";
  PtyDevice dev(path);
  int ready[2];
  int release[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(release), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY);
    const bool locked = fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    (void)!::write(ready[1], locked ? "y" : "n", 1);
    char c;
    (void)!::read(release[0], &c, 1);
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ASSERT_EQ(c, 'y');
  auto link = make_serial_link(path, 9600);
  EXPECT_FALSE(link->open());
  EXPECT_TRUE(link->busy());
  EXPECT_EQ(lock_holder_pid(path), child);
  EXPECT_NE(link->error().find("PID " + std::to_string(child)), std::string::npos)
      << link->error();
  ASSERT_EQ(::write(release[1], "x", 1), 1);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(link->open()) << link->error();
  for (int fd : {ready[0], ready[1], release[0], release[1]}) ::close(fd);
}

TEST(PtyDevice, ALiveDeviceOwnsItsLinkAndASecondIsRefused) {
  test_support::TempDir dir;
  const std::string path = dir.path() + "/laser";
  PtyDevice first(path);
  const std::string slave = first.slave_path();
  EXPECT_TRUE(std::filesystem::exists(first.lock_path()));
  try {
    PtyDevice second(path);
    ADD_FAILURE() << "a second device took over a live device's link";
  } catch (const std::runtime_error& e) {
    const std::string why = e.what();
    EXPECT_NE(why.find(path), std::string::npos) << why;
    EXPECT_NE(why.find("PID " + std::to_string(::getpid())), std::string::npos) << why;
  }
  // The refused one changed nothing: the link still leads to the first device.
  EXPECT_EQ(std::filesystem::read_symlink(path).string(), slave);
  // Unplugged, it still owns the path (it comes back there).
  first.unplug();
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_THROW(PtyDevice again(path), std::runtime_error);
}

TEST(PtyDevice, AStaleLinkAndLockFileAreTakenOverAndRemovedOnDestruction) {
  test_support::TempDir dir;
  const std::string path = dir.path() + "/ptu";
  // What a crashed emulator leaves: a link to a pty that is gone, and a lock file nobody holds.
  std::filesystem::create_symlink("/dev/pts/eyecontact-gone", path);
  { std::ofstream(path + ".lock") << "999999\n"; }
  {
    PtyDevice dev(path);
    EXPECT_EQ(std::filesystem::read_symlink(path).string(), dev.slave_path());
    auto link = make_serial_link(path, 9600);
    ASSERT_TRUE(link->open()) << link->error();
  }
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(path)));
  EXPECT_FALSE(std::filesystem::exists(path + ".lock"));
}

TEST(SerialLink, MissingDeviceIsAnErrorValue) {
  auto link = make_serial_link("/dev/eyecontact-does-not-exist", 9600);
  EXPECT_FALSE(link->open());
  EXPECT_FALSE(link->is_open());
  EXPECT_FALSE(link->write("x", 100ms));
  char buf[4];
  EXPECT_EQ(link->read(buf, 10ms).status, ReadStatus::kClosed);
}

TEST(TcpLink, TalksToALoopbackPeerAndSeesItClose) {
  const int srv = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(srv, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  ::getsockname(srv, reinterpret_cast<sockaddr*>(&a), &len);
  ::listen(srv, 1);
  const unsigned short port = ntohs(a.sin_port);
  std::thread peer([srv] {
    const int c = ::accept(srv, nullptr, nullptr);
    char buf[8];
    const ssize_t n = ::read(c, buf, 3);
    if (n == 3) (void)!::write(c, "00P\n", 4);
    ::close(c);
  });
  auto link = make_tcp_link("127.0.0.1", port);
  ASSERT_TRUE(link->open()) << link->error();
  ASSERT_TRUE(link->write("QT\n", 1s));
  EXPECT_EQ(read_exactly(*link, 4, 2s), "00P\n");
  char buf[8];
  ReadResult r;
  for (int i = 0; i < 20; ++i) {
    r = link->read(buf, 50ms);
    if (r.status != ReadStatus::kTimeout) break;
  }
  EXPECT_EQ(r.status, ReadStatus::kClosed);
  peer.join();
  ::close(srv);
}

using test_support::refuse_as_a_closed_port;
using test_support::refuse_as_the_ip_policy;

TEST(TcpLink, AConnectTheServicesIpPolicyRefusesSaysSoAndNamesWhatToRun) {
  auto link = make_tcp_link("127.0.0.1", 10940, &refuse_as_the_ip_policy);
  EXPECT_FALSE(link->open());
  EXPECT_FALSE(link->is_open());
  EXPECT_EQ(link->error(),
            "connect to 127.0.0.1:10940: blocked by the service's IP policy (IPAddressAllow); run "
            "`eyecontact service-network` and install its drop-in (docs/operations.md, \"The "
            "network\")");
  // The UrgDriver logs the link's words (tests/unit/devices/scip/test_urg_driver.cpp).
}

TEST(TcpLink, OtherConnectFailuresKeepTheirOwnWords) {
  auto link = make_tcp_link("127.0.0.1", 10940, &refuse_as_a_closed_port);
  EXPECT_FALSE(link->open());
  EXPECT_EQ(link->error(), "cannot connect to 127.0.0.1:10940: Connection refused");
}

}  // namespace
}  // namespace eyecontact::serial
