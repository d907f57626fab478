#pragma once
// PtyDevice: the device side of an emulated serial line. Creates a pseudo-terminal and publishes
// its slave under a stable path (a symlink, like udev's /dev/eyecontact-laser), so a driver opens
// the emulator exactly as it opens hardware. unplug() removes the link and closes the master (the
// driver sees EOF/EIO, then ENOENT on reopen); replug() creates a fresh pty at the same path.

#include <chrono>
#include <span>
#include <string>
#include <string_view>

namespace eyecontact::serial {

class PtyDevice {
 public:
  // Creates the pty and the symlink at link_path (replacing a stale symlink, never a file).
  explicit PtyDevice(std::string link_path);
  ~PtyDevice();
  PtyDevice(const PtyDevice&) = delete;
  PtyDevice& operator=(const PtyDevice&) = delete;

  const std::string& link_path() const { return link_path_; }
  const std::string& slave_path() const { return slave_path_; }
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
  std::string link_path_;
  std::string slave_path_;
  int master_ = -1;
  int slave_keepalive_ = -1;  // keeps the pty alive while no driver has it open
};

}  // namespace eyecontact::serial
