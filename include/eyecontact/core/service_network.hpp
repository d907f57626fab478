#pragma once
// The network the configuration names, for the service's IP policy. systemd/eyecontactd.service
// denies every address but localhost (IPAddressDeny=any, IPAddressAllow=localhost); a lab whose
// laser is on Ethernet (devices.laser.port tcp:HOST:PORT), whose camera is a network stream
// (vision.camera.device, vision.fdm.device as http://, rtsp://, … URLs) or whose head poses come
// from a tracker on another PC (vision.source udp, vision.udp.allow_from) allows exactly those
// addresses with a drop-in that `eyecontact service-network` prints (docs/operations.md,
// "The network"). The functional core of that command: which endpoints a config uses, and the drop-in
// for their addresses. Resolving host names is the command's (IPAddressAllow= takes addresses).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "eyecontact/core/config.hpp"

namespace eyecontact {

// One network endpoint a config uses.
struct NetworkEndpoint {
  std::string key;    // the config key, e.g. "devices.laser.port"
  std::string value;  // its value as written, e.g. "tcp:10.0.0.5:10940"
  std::string host;   // host name or address (no brackets), or an IPv4 prefix (allow_from)
  int port = 0;       // 0: any (a tracker's source address)
  // Why no host could be taken from the value (an unreadable URL); empty when host is set.
  std::string problem;
};

// The host and port of a network stream URL (http, https, rtsp, tcp, udp; user:password@ and
// [IPv6] understood; http 80, https 443, rtsp 554 when no port is written). Nothing for a value
// that is not such a URL (a device, a file); an endpoint with `problem` set for one without host.
std::optional<NetworkEndpoint> stream_endpoint(std::string_view key, std::string_view url);

// Every endpoint the config uses, in this order: devices.laser.port and devices.ptu.port when
// tcp:HOST:PORT; vision.camera.device when the person camera runs (camera_head_configured) and is
// a stream URL; vision.fdm.device when the FDM runs and is one; each prefix of
// vision.udp.allow_from when vision.source is udp; with ros2.enabled, each of ros2.peers, or (peers
// none: multicast discovery) the RTPS discovery group 239.255.0.1 at port 7400 + 250 × domain_id.
// Empty for a config with nothing on the network.
std::vector<NetworkEndpoint> network_endpoints(const Config& config);

// Whether an address (IPv4, IPv6, or IPv4 prefix text) is loopback: the unit allows it already.
bool is_loopback_address(std::string_view address);
// Whether `host` is written as an address (IPv4 dotted quad, IPv6, or an IPv4 prefix), not a name.
bool is_numeric_host(std::string_view host);

// An endpoint and the addresses its host stands for (itself when numeric, else what it resolved
// to; `resolved` says which).
struct ResolvedEndpoint {
  NetworkEndpoint endpoint;
  std::vector<std::string> addresses;
  bool resolved = false;
};

// The drop-in for /etc/systemd/system/eyecontactd.service.d/network.conf: a [Service] section
// with one IPAddressAllow= line per address that is not loopback (each once), every endpoint
// named in a comment above its line; with nothing networked, [Service] and comments only.
// `config_source` names the config in the header comment.
std::string render_network_dropin(const std::vector<ResolvedEndpoint>& endpoints,
                                  std::string_view config_source);

// "WHAT: blocked by the service's IP policy (IPAddressAllow); run `eyecontact service-network` …":
// the plain words for an EPERM from a connect, sendto or write to the network (systemd's
// IPAddressDeny=/IPAddressAllow= filter answers so), naming what to change.
std::string blocked_by_ip_policy(std::string_view what);

}  // namespace eyecontact
