#pragma once
// Stand-ins for ::connect that fail at once with a chosen errno, for the links' and the camera
// check's connect seams (serial::ConnectFn).

#include <sys/socket.h>

#include <cerrno>

namespace eyecontact::test_support {

// What the kernel's cgroup IP filter answers under systemd's IPAddressDeny=: EPERM, at once.
inline int refuse_as_the_ip_policy(int, const sockaddr*, socklen_t) {
  errno = EPERM;
  return -1;
}
// A host that is reachable but has nothing listening on the port.
inline int refuse_as_a_closed_port(int, const sockaddr*, socklen_t) {
  errno = ECONNREFUSED;
  return -1;
}

}  // namespace eyecontact::test_support
