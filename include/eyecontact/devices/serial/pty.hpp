#pragma once
// PtyDevice: the device side of an emulated serial line. Creates a pseudo-terminal and publishes
// its slave under a stable path (a symlink, like udev's /dev/eyecontact-laser), so a driver opens
// the emulator exactly as it opens hardware. unplug() removes the link and closes the master (the
// driver sees EOF/EIO, then ENOENT on reopen); replug() creates a fresh pty at the same path.
//
// One emulator per link: the device owns its link path through an exclusive flock(2) on
// `<link>.lock` (which holds its PID), from construction to destruction — unplugged or not. A
// second device on a path a live one owns is refused (the constructor throws, naming the owner's
// PID); a link and lock file left by one that crashed hold no lock and are taken over. The
// destructor removes the link and the lock file.

#include <chrono>
#include <span>
#include <string>
#include <string_view>

namespace eyecontact::serial {

class PtyDevice {
 public:
  // Creates the pty and the symlink at link_path (replacing a stale symlink, never a file).
  // Throws std::runtime_error when a live device owns link_path, or it cannot be created.
  explicit PtyDevice(std::string link_path);
  ~PtyDevice();
  PtyDevice(const PtyDevice&) = delete;
  PtyDevice& operator=(const PtyDevice&) = delete;

  const std::string& link_path() const { return link_path_; }
  const std::string& slave_path() const { return slave_path_; }
  std::string lock_path() const { return link_path_ + ".lock"; }
  bool plugged() const { return master_ >= 0; }

  // Device side I/O on the master. read() waits up to timeout; returns bytes read (0 on
  // timeout or when unplugged).
  std::size_t read(std::span<char> buffer, std::chrono::milliseconds timeout);
  // Writes all bytes (drops them when unplugged, like a cable that is not there). Returns the
  // number written.
  std::size_t write(std::string_view bytes);
  // Like write(), but gives up after `timeout` when the pty's buffer stays full (nobody reads the
  // slave): the rest is dropped, as a sensor's USB buffer drops what no host fetches. Returns
  // the number of bytes written. An emulator uses it so that a host that went away never blocks
  // the emulator's thread.
  std::size_t write(std::string_view bytes, std::chrono::milliseconds timeout);

  void unplug();
  void replug();

 private:
  void create();
  void close_fds();
  void own_link();
  void release_link();
  std::string link_path_;
  std::string slave_path_;
  int master_ = -1;
  int slave_keepalive_ = -1;  // keeps the pty alive while no driver has it open
  int link_lock_ = -1;        // <link>.lock, flocked: this device owns the link path
};

}  // namespace eyecontact::serial
