#pragma once
// Link: the byte transport under a device driver — a serial port (a real RS-232/USB line or a
// pseudo-terminal in tests and simulation) or a TCP socket (Ethernet Hokuyo models). The codecs
// never see a Link; drivers move bytes between the two. Blocking calls with timeouts, for driver
// threads only. A Link reports trouble as values (ReadStatus, error text), never by throwing, so
// that a pulled cable is "normal weather" a driver reconnects from.

#include <sys/socket.h>

#include <chrono>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace eyecontact::serial {

enum class ReadStatus {
  kData,     // n > 0 bytes were read
  kTimeout,  // nothing within the timeout; the link is fine
  kClosed,   // end of file / hang-up: the device went away (unplugged, emulator closed)
  kError,    // an I/O error (EIO, ENXIO …): see error()
};

struct ReadResult {
  ReadStatus status = ReadStatus::kTimeout;
  std::size_t n = 0;
};

class Link {
 public:
  virtual ~Link() = default;
  // Opens (or reopens) the link. False with error() set when the device is not there, or when
  // another process owns it (busy()). A serial link owns its port while it is open: one owner
  // per port, so that two programs never split one device's replies between them.
  virtual bool open() = 0;
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  // Waits up to `timeout` for bytes.
  virtual ReadResult read(std::span<char> buffer, std::chrono::milliseconds timeout) = 0;
  // Writes every byte (or fails: false with error() set, and the link should be reopened).
  virtual bool write(std::string_view bytes, std::chrono::milliseconds timeout) = 0;
  // Discards whatever input is buffered (start-up resync).
  virtual void drain_input() = 0;
  // Changes the bit rate of an open serial link (no-op for TCP). False if refused.
  virtual bool set_baud(unsigned baud) = 0;
  virtual const std::string& error() const = 0;
  // "serial /dev/ttyACM0 @115200" or "tcp 192.168.0.10:10940", for logs.
  virtual std::string describe() const = 0;
  // Whether the device node is there (false once a USB adapter is unplugged and udev removed
  // the node): tells a pulled cable from an I/O error after a failed read. Links without a
  // node (TCP, in-process) are always present.
  virtual bool present() const { return true; }
  // Whether the last open() failed because another process owns the port (holds its lock);
  // error() then names the port and, where it can be found, the owner's PID. Links that are not
  // files (TCP, in-process) are never busy.
  virtual bool busy() const { return false; }
};

// A serial port (termios device or pty slave) driven through Boost.Asio: 8N1, raw, no flow
// control. Asio stays inside src/devices/serial/ (its headers are slow to compile).
// Ownership: open() takes an exclusive, non-blocking flock(2) on the port and keeps it until
// close(), so a second eyecontactd or `eyecontact probe` on the same port is refused (busy())
// instead of stealing replies; flock binds root too. Real serial ports are also put in
// exclusive mode (TIOCEXCL), which refuses even a plain open(2) by a program that takes no lock —
// except for a process with CAP_SYS_ADMIN (root), which TIOCEXCL does not bind.
std::unique_ptr<Link> make_serial_link(std::string path, unsigned baud);
// The PID of the process holding a flock(2) on the file at `path` (following symlinks), from
// /proc/locks; 0 when there is none or it cannot be found (another PID namespace, no /proc).
// Best effort, for messages: a lock can change hands while this reads.
int lock_holder_pid(const std::string& path);
// "PID 1234 (eyecontactd)", or "another process" when the PID cannot be found.
std::string describe_lock_holder(const std::string& path);
// How a TCP link starts connecting its (non-blocking) socket: ::connect unless a test puts in a
// function that fails with a chosen errno — EPERM, as the kernel's cgroup IP filter answers under
// systemd's IPAddressDeny= — without any traffic.
using ConnectFn = int (*)(int fd, const sockaddr* address, socklen_t length);
// A TCP connection to host:port (SCIP over Ethernet). A connect or write that the service's IP
// policy refuses (EPERM) is reported in the words of blocked_by_ip_policy
// (core/service_network.hpp).
std::unique_ptr<Link> make_tcp_link(std::string host, unsigned short port,
                                    ConnectFn connect = nullptr);


}  // namespace eyecontact::serial
