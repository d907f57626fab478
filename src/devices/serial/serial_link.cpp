// Serial and TCP links on Boost.Asio. Asio's headers stay in this file (they are slow to
// compile). Every read and write runs the io_context for at most its timeout, so a dead device
// costs a timeout, never a hang.

#include <utility>  // before Asio: GCC 12 + Boost 1.74 in C++20 needs std::exchange declared
#include <boost/asio.hpp>

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
// The function-like macros major()/minor() would reach the files a unity build puts after this
// one; gnu_dev_major()/gnu_dev_minor() are what they stand for.
#undef major
#undef minor
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "eyecontact/core/service_network.hpp"
#include "eyecontact/devices/serial/link.hpp"

namespace eyecontact::serial {
namespace {

namespace asio = boost::asio;

// Runs one async operation for at most `timeout`; cancels it on timeout.
template <class Stream, class Start>
std::pair<boost::system::error_code, std::size_t> run_with_timeout(
    asio::io_context& io, Stream& stream, std::chrono::milliseconds timeout, Start&& start) {
  std::optional<boost::system::error_code> result;
  std::size_t n = 0;
  io.restart();
  start([&](const boost::system::error_code& ec, std::size_t bytes) {
    result = ec;
    n = bytes;
  });
  io.run_for(timeout);
  if (!result) {
    boost::system::error_code ignored;
    stream.cancel(ignored);
    io.restart();
    io.run();  // let the cancelled handler run
    return {asio::error::timed_out, n};
  }
  return {*result, n};
}

ReadStatus classify(const boost::system::error_code& ec) {
  if (ec == asio::error::eof || ec == asio::error::connection_reset ||
      ec == asio::error::broken_pipe || ec == asio::error::not_connected)
    return ReadStatus::kClosed;
  return ReadStatus::kError;
}

// UNIX98 pseudo-terminal slaves (/dev/pts/N): majors 136..143 (Linux's UNIX98_PTY_SLAVE_MAJOR and
// the seven after it).
constexpr unsigned kPtySlaveMajorFirst = 136;
constexpr unsigned kPtySlaveMajorLast = 143;

bool is_pty_slave(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISCHR(st.st_mode)) return false;
  const unsigned m = gnu_dev_major(st.st_rdev);
  return m >= kPtySlaveMajorFirst && m <= kPtySlaveMajorLast;
}

class SerialLink final : public Link {
 public:
  SerialLink(std::string path, unsigned baud) : path_(std::move(path)), baud_(baud), port_(io_) {}

  bool open() override {
    close();
    busy_ = false;
    // Opened and locked by hand before Asio gets the descriptor: Asio's own open() writes its
    // default line settings (tcsetattr) at once, which a refused second opener must not do to
    // the owner's line.
    const int fd = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
      const int err = errno;
      if (err == EBUSY) {
        // Refused by another owner's TIOCEXCL (take_ownership).
        busy_ = true;
        error_ = busy_message();
      } else {
        error_ = fmt::format("cannot open {}: {}", path_, std::strerror(err));
      }
      return false;
    }
    if (!take_ownership(fd)) {
      ::close(fd);
      return false;
    }
    boost::system::error_code ec;
    port_.assign(fd, ec);
    if (ec) {
      error_ = fmt::format("cannot use {}: {}", path_, ec.message());
      if (exclusive_) ::ioctl(fd, TIOCNXCL);
      exclusive_ = false;
      ::close(fd);
      return false;
    }
    // Raw bytes, as Asio's open() sets them: no echo, no line editing, no CR/LF translation, no
    // software flow control; the receiver on, modem lines ignored.
    termios t{};
    if (::tcgetattr(fd, &t) == 0) {
      ::cfmakeraw(&t);
      t.c_iflag |= IGNPAR;
      t.c_cflag |= CREAD | CLOCAL;
      if (::tcsetattr(fd, TCSANOW, &t) != 0) ec.assign(errno, boost::system::system_category());
    } else {
      ec.assign(errno, boost::system::system_category());
    }
    using sp = asio::serial_port_base;
    if (!ec) port_.set_option(sp::baud_rate(baud_), ec);
    if (!ec) port_.set_option(sp::character_size(8), ec);
    if (!ec) port_.set_option(sp::parity(sp::parity::none), ec);
    if (!ec) port_.set_option(sp::stop_bits(sp::stop_bits::one), ec);
    if (!ec) port_.set_option(sp::flow_control(sp::flow_control::none), ec);
    if (ec) {
      error_ = fmt::format("cannot configure {} for {} 8N1: {}", path_, baud_, ec.message());
      close();
      return false;
    }
    error_.clear();
    return true;
  }

  void close() override {
    boost::system::error_code ignored;
    if (!port_.is_open()) return;
    // Out of exclusive mode first: a pty's other end (an emulator) may keep the tty alive, and
    // the next owner must be able to open it. The flock goes with the descriptor.
    if (exclusive_) ::ioctl(port_.native_handle(), TIOCNXCL);
    exclusive_ = false;
    port_.close(ignored);
  }

  bool is_open() const override { return port_.is_open(); }
  bool busy() const override { return busy_; }

  ReadResult read(std::span<char> buffer, std::chrono::milliseconds timeout) override {
    if (!port_.is_open()) return {ReadStatus::kClosed, 0};
    auto [ec, n] = run_with_timeout(io_, port_, timeout, [&](auto handler) {
      port_.async_read_some(asio::buffer(buffer.data(), buffer.size()), handler);
    });
    if (ec == asio::error::timed_out) return {ReadStatus::kTimeout, 0};
    if (ec) {
      error_ = fmt::format("read {}: {}", path_, ec.message());
      return {classify(ec), 0};
    }
    return {ReadStatus::kData, n};
  }

  bool write(std::string_view bytes, std::chrono::milliseconds timeout) override {
    if (!port_.is_open()) {
      error_ = path_ + " is not open";
      return false;
    }
    auto [ec, n] = run_with_timeout(io_, port_, timeout, [&](auto handler) {
      asio::async_write(port_, asio::buffer(bytes.data(), bytes.size()), handler);
    });
    if (ec) {
      error_ = fmt::format("write {}: {}", path_, ec.message());
      return false;
    }
    return n == bytes.size();
  }

  void drain_input() override {
    if (port_.is_open()) ::tcflush(port_.native_handle(), TCIFLUSH);
  }

  bool set_baud(unsigned baud) override {
    baud_ = baud;
    if (!port_.is_open()) return true;
    boost::system::error_code ec;
    port_.set_option(asio::serial_port_base::baud_rate(baud), ec);
    if (ec) error_ = fmt::format("cannot set {} to {} bit/s: {}", path_, baud, ec.message());
    return !ec;
  }

  const std::string& error() const override { return error_; }
  std::string describe() const override { return fmt::format("serial {} @{}", path_, baud_); }
  bool present() const override { return ::access(path_.c_str(), F_OK) == 0; }

 private:
  // One owner per port, for as long as the link is open. False with error_ (and busy_) set.
  // O_CLOEXEC at open: a program started from this process does not inherit the descriptor, so
  // the lock ends with the link.
  bool take_ownership(int fd) {
    // flock(2) binds every process, root included, that asks for it: eyecontactd and the probe
    // commands all do. Non-blocking: a busy port is an answer, not a wait.
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err == EWOULDBLOCK) {
        busy_ = true;
        error_ = busy_message();
      } else {
        error_ = fmt::format("cannot lock {}: {}", path_, std::strerror(err));
      }
      return false;
    }
    // TIOCEXCL on top: further open(2)s of the tty fail with EBUSY even for programs that take no
    // lock (a terminal program, another driver) — but not for a process with CAP_SYS_ADMIN: it
    // does not bind root, so flock above is what holds there. Not on a pty slave: its master side
    // (an emulator) keeps the tty alive, so a flag left by an owner that was killed before it
    // could clear it would lock everyone else out until the emulator restarts; on a real port
    // the kernel clears the flag when the last descriptor closes.
    if (!is_pty_slave(fd) && ::ioctl(fd, TIOCEXCL) == 0) exclusive_ = true;
    return true;
  }

  std::string busy_message() const {
    return fmt::format("{} is busy: held by {} (one owner per port)", path_,
                       describe_lock_holder(path_));
  }

  std::string path_;
  unsigned baud_;
  asio::io_context io_;
  asio::serial_port port_;
  std::string error_;
  bool busy_ = false;
  bool exclusive_ = false;  // TIOCEXCL set on the open port
};

// An Ethernet sensor is not a file: there is nothing to flock, so a TCP link never reports
// busy(). Whether a second client is refused is up to the sensor's own TCP server.
class TcpLink final : public Link {
 public:
  TcpLink(std::string host, unsigned short port, ConnectFn connect)
      : host_(std::move(host)), port_(port), connect_(connect ? connect : &::connect),
        socket_(io_) {}

  bool open() override {
    close();
    boost::system::error_code ec;
    asio::ip::tcp::resolver resolver(io_);
    auto endpoints = resolver.resolve(host_, std::to_string(port_), ec);
    if (ec) {
      error_ = fmt::format("cannot resolve {}: {}", host_, ec.message());
      return false;
    }
    // Each address in turn, a non-blocking connect() (connect_) awaited for at most 3 s.
    int policy_errno = 0;
    std::string last;
    for (const auto& entry : endpoints) {
      const asio::ip::tcp::endpoint ep = entry.endpoint();
      const std::string where = ep.address().is_v6()
                                    ? fmt::format("[{}]:{}", ep.address().to_string(), ep.port())
                                    : fmt::format("{}:{}", ep.address().to_string(), ep.port());
      const int e = connect_one(ep);
      if (e == 0) {
        socket_.set_option(asio::ip::tcp::no_delay(true), ec);
        error_.clear();
        return true;
      }
      close();
      if (e == EPERM) policy_errno = e;
      last = e == EPERM ? blocked_by_ip_policy("connect to " + where)
                        : fmt::format("cannot connect to {}: {}", where, std::strerror(e));
      if (policy_errno) break;  // the same policy refuses the other addresses
    }
    error_ = last.empty() ? fmt::format("cannot connect to {}:{}: no address", host_, port_) : last;
    return false;
  }

  void close() override {
    boost::system::error_code ignored;
    if (socket_.is_open()) socket_.close(ignored);
  }
  bool is_open() const override { return socket_.is_open(); }

  ReadResult read(std::span<char> buffer, std::chrono::milliseconds timeout) override {
    if (!socket_.is_open()) return {ReadStatus::kClosed, 0};
    auto [ec, n] = run_with_timeout(io_, socket_, timeout, [&](auto handler) {
      socket_.async_read_some(asio::buffer(buffer.data(), buffer.size()), handler);
    });
    if (ec == asio::error::timed_out) return {ReadStatus::kTimeout, 0};
    if (ec) {
      error_ = fmt::format("read {}:{}: {}", host_, port_, ec.message());
      return {classify(ec), 0};
    }
    return {ReadStatus::kData, n};
  }

  bool write(std::string_view bytes, std::chrono::milliseconds timeout) override {
    if (!socket_.is_open()) {
      error_ = "not connected";
      return false;
    }
    auto [ec, n] = run_with_timeout(io_, socket_, timeout, [&](auto handler) {
      asio::async_write(socket_, asio::buffer(bytes.data(), bytes.size()), handler);
    });
    if (ec) {
      error_ = ec == boost::system::errc::operation_not_permitted
                   ? blocked_by_ip_policy(fmt::format("write to {}:{}", host_, port_))
                   : fmt::format("write {}:{}: {}", host_, port_, ec.message());
      return false;
    }
    return n == bytes.size();
  }

  void drain_input() override {
    if (!socket_.is_open()) return;
    char buf[4096];
    boost::system::error_code ec;
    while (socket_.available(ec) > 0 && !ec) socket_.read_some(asio::buffer(buf), ec);
  }
  bool set_baud(unsigned) override { return true; }
  const std::string& error() const override { return error_; }
  std::string describe() const override { return fmt::format("tcp {}:{}", host_, port_); }

 private:
  // 0 when connected, else the errno of the failure (ETIMEDOUT after 3 s).
  int connect_one(const asio::ip::tcp::endpoint& ep) {
    boost::system::error_code ec;
    socket_.open(ep.protocol(), ec);
    if (ec) return ec.value();
    socket_.non_blocking(true, ec);
    if (ec) return ec.value();
    if (connect_(socket_.native_handle(), ep.data(), static_cast<socklen_t>(ep.size())) == 0)
      return 0;
    if (errno != EINPROGRESS) return errno;
    auto [wec, unused] = run_with_timeout(io_, socket_, std::chrono::seconds(3), [&](auto handler) {
      socket_.async_wait(asio::ip::tcp::socket::wait_write,
                         [handler](const boost::system::error_code& e) { handler(e, 0); });
    });
    (void)unused;
    if (wec == asio::error::timed_out) return ETIMEDOUT;
    if (wec) return wec.value();
    int so_error = 0;
    socklen_t len = sizeof so_error;
    if (::getsockopt(socket_.native_handle(), SOL_SOCKET, SO_ERROR, &so_error, &len) != 0)
      return errno;
    return so_error;
  }

  std::string host_;
  unsigned short port_;
  ConnectFn connect_;
  asio::io_context io_;
  asio::ip::tcp::socket socket_;
  std::string error_;
};

}  // namespace

int lock_holder_pid(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return 0;
  // /proc/locks: "1: FLOCK  ADVISORY  WRITE 1234 00:19:3 0 EOF" — the PID, then the device of
  // the file system (major:minor in hex) and the inode. Waiters ("1: -> FLOCK …") hold nothing.
  std::ifstream in("/proc/locks");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string id, kind, mode, access, where;
    int pid = 0;
    if (!(f >> id >> kind) || kind == "->") continue;
    if (!(f >> mode >> access >> pid >> where)) continue;
    unsigned maj = 0, min = 0;
    unsigned long long ino = 0;
    if (std::sscanf(where.c_str(), "%x:%x:%llu", &maj, &min, &ino) != 3) continue;
    if (maj == gnu_dev_major(st.st_dev) && min == gnu_dev_minor(st.st_dev) && ino == st.st_ino &&
        pid > 0)
      return pid;
  }
  return 0;
}

std::string describe_lock_holder(const std::string& path) {
  const int pid = lock_holder_pid(path);
  if (pid <= 0) return "another process";
  std::string comm;
  std::ifstream in(fmt::format("/proc/{}/comm", pid));
  std::getline(in, comm);
  return comm.empty() ? fmt::format("PID {}", pid) : fmt::format("PID {} ({})", pid, comm);
}

std::unique_ptr<Link> make_serial_link(std::string path, unsigned baud) {
  return std::make_unique<SerialLink>(std::move(path), baud);
}

std::unique_ptr<Link> make_tcp_link(std::string host, unsigned short port, ConnectFn connect) {
  return std::make_unique<TcpLink>(std::move(host), port, connect);
}

}  // namespace eyecontact::serial
