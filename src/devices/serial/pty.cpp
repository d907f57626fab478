#include "eyecontact/devices/serial/pty.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

#include "eyecontact/devices/serial/link.hpp"

namespace eyecontact::serial {

PtyDevice::PtyDevice(std::string link_path) : link_path_(std::move(link_path)) {
  own_link();
  try {
    create();
  } catch (...) {
    release_link();
    throw;
  }
}

PtyDevice::~PtyDevice() {
  unplug();
  release_link();
}

void PtyDevice::own_link() {
  const std::string lock = lock_path();
  // A few rounds: the previous owner may remove its lock file between our open and our flock.
  for (int round = 0; round < 3; ++round) {
    const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) throw std::system_error(errno, std::generic_category(), "open " + lock);
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd);
      if (err == EWOULDBLOCK)
        throw std::runtime_error(link_path_ + " belongs to a running emulator: " +
                                 describe_lock_holder(lock) + " holds " + lock +
                                 "; refusing to take it over");
      throw std::system_error(err, std::generic_category(), "flock " + lock);
    }
    // Only a lock on the file that is at the path now counts (not one its owner just removed).
    struct stat held {}, now {};
    if (::fstat(fd, &held) == 0 && ::stat(lock.c_str(), &now) == 0 && held.st_dev == now.st_dev &&
        held.st_ino == now.st_ino) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      // The PID in the file is for people reading it; the lock is what counts.
      (void)!::ftruncate(fd, 0);
      (void)!::write(fd, pid.data(), pid.size());
      link_lock_ = fd;
      return;
    }
    ::close(fd);
  }
  throw std::runtime_error("cannot take " + lock + ": it keeps being replaced");
}

void PtyDevice::release_link() {
  if (link_lock_ < 0) return;
  // Removed while still locked: whoever opened it just before gets a lock on a file that is no
  // longer at the path, which own_link()'s check refuses (it then makes a fresh one).
  ::unlink(lock_path().c_str());
  ::close(link_lock_);
  link_lock_ = -1;
}

void PtyDevice::create() {
  int master = -1, slave = -1;
  char name[256] = {};
  if (openpty(&master, &slave, name, nullptr, nullptr) != 0)
    throw std::system_error(errno, std::generic_category(), "openpty");
  // Raw mode on the slave: the line discipline must not echo, translate CR/LF or buffer lines —
  // a serial device sends bytes, not terminal text.
  termios t{};
  tcgetattr(slave, &t);
  cfmakeraw(&t);
  tcsetattr(slave, TCSANOW, &t);
  fcntl(master, F_SETFD, FD_CLOEXEC);
  // Non-blocking master: write() waits in poll() (EAGAIN path), so a timed write can give up.
  fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
  fcntl(slave, F_SETFD, FD_CLOEXEC);
  master_ = master;
  slave_keepalive_ = slave;
  slave_path_ = name;
  struct stat st {};
  if (lstat(link_path_.c_str(), &st) == 0) {
    if (!S_ISLNK(st.st_mode)) {
      close_fds();
      throw std::runtime_error(link_path_ + " exists and is not a symlink; refusing to replace it");
    }
    ::unlink(link_path_.c_str());
  }
  if (::symlink(slave_path_.c_str(), link_path_.c_str()) != 0) {
    const int err = errno;
    close_fds();
    throw std::system_error(err, std::generic_category(), "symlink " + link_path_);
  }
}

std::size_t PtyDevice::read(std::span<char> buffer, std::chrono::milliseconds timeout) {
  if (master_ < 0) {
    ::usleep(static_cast<useconds_t>(std::chrono::microseconds(timeout).count()));
    return 0;
  }
  pollfd p{master_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return 0;
  const ssize_t n = ::read(master_, buffer.data(), buffer.size());
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

std::size_t PtyDevice::write(std::string_view bytes) {
  if (master_ < 0) return 0;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(master_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN) {
        pollfd p{master_, POLLOUT, 0};
        ::poll(&p, 1, 100);
        continue;
      }
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  return done;
}

std::size_t PtyDevice::write(std::string_view bytes, std::chrono::milliseconds timeout) {
  if (master_ < 0) return 0;
  std::size_t done = 0;
  int waited_ms = 0;
  const int timeout_ms = static_cast<int>(timeout.count());
  while (done < bytes.size()) {
    const ssize_t n = ::write(master_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN && waited_ms < timeout_ms) {
        constexpr int kSliceMs = 10;
        pollfd p{master_, POLLOUT, 0};
        ::poll(&p, 1, kSliceMs);
        waited_ms += kSliceMs;
        continue;
      }
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  return done;
}

void PtyDevice::close_fds() {
  if (slave_keepalive_ >= 0) ::close(slave_keepalive_);
  if (master_ >= 0) ::close(master_);
  slave_keepalive_ = -1;
  master_ = -1;
}

void PtyDevice::unplug() {
  if (master_ < 0) return;
  ::unlink(link_path_.c_str());  // the device node disappears first, as with a USB unplug
  close_fds();
}

void PtyDevice::replug() {
  if (master_ >= 0) return;
  create();
}

}  // namespace eyecontact::serial
