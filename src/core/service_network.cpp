#include "eyecontact/core/service_network.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <algorithm>

#include <fmt/format.h>

namespace eyecontact {

namespace {

struct Scheme {
  std::string_view prefix;
  int default_port;  // 0: the URL must name one
};
constexpr Scheme kSchemes[] = {
    {"http://", 80}, {"https://", 443}, {"rtsp://", 554}, {"tcp://", 0}, {"udp://", 0}};

// "HOST:PORT" or "[V6]:PORT" (or without the port): host without brackets, port or 0, false when
// unreadable.
bool split_host_port(std::string_view authority, std::string& host, int& port) {
  port = 0;
  std::string_view rest;
  if (!authority.empty() && authority.front() == '[') {
    const auto close = authority.find(']');
    if (close == std::string_view::npos) return false;
    host = std::string(authority.substr(1, close - 1));
    rest = authority.substr(close + 1);
    if (!rest.empty() && rest.front() != ':') return false;
  } else {
    const auto colon = authority.rfind(':');
    host = std::string(authority.substr(0, colon));
    rest = colon == std::string_view::npos ? std::string_view{} : authority.substr(colon);
  }
  if (!rest.empty()) {
    const std::string_view digits = rest.substr(1);
    if (digits.empty() || digits.size() > 5 ||
        digits.find_first_not_of("0123456789") != std::string_view::npos)
      return false;
    port = std::stoi(std::string(digits));
    if (port < 1 || port > 65535) return false;
  }
  return true;
}

std::optional<NetworkEndpoint> tcp_port_endpoint(std::string_view key, std::string_view port) {
  if (port.rfind("tcp:", 0) != 0) return std::nullopt;
  NetworkEndpoint e;
  e.key = std::string(key);
  e.value = std::string(port);
  if (!split_host_port(port.substr(4), e.host, e.port) || e.host.empty() || e.port == 0) {
    e.host.clear();
    e.problem = "allowed: tcp:HOST:PORT";
  }
  return e;
}

}  // namespace

std::optional<NetworkEndpoint> stream_endpoint(std::string_view key, std::string_view url) {
  for (const Scheme& s : kSchemes) {
    if (url.rfind(s.prefix, 0) != 0) continue;
    NetworkEndpoint e;
    e.key = std::string(key);
    e.value = std::string(url);
    std::string_view authority = url.substr(s.prefix.size());
    authority = authority.substr(0, authority.find_first_of("/?#"));
    if (const auto at = authority.rfind('@'); at != std::string_view::npos)
      authority = authority.substr(at + 1);  // user:password@
    if (!split_host_port(authority, e.host, e.port) || e.host.empty()) {
      e.host.clear();
      e.problem = fmt::format("the URL names no host (allowed: {}HOST[:PORT]/…)", s.prefix);
      return e;
    }
    if (e.port == 0) e.port = s.default_port;
    if (e.port == 0) {
      e.host.clear();
      e.problem = fmt::format("the URL names no port (allowed: {}HOST:PORT)", s.prefix);
    }
    return e;
  }
  return std::nullopt;
}

std::vector<NetworkEndpoint> network_endpoints(const Config& c) {
  std::vector<NetworkEndpoint> out;
  for (const auto& [key, port] : {std::pair{"devices.laser.port", &c.devices.laser.port},
                                  std::pair{"devices.ptu.port", &c.devices.ptu.port}})
    if (auto e = tcp_port_endpoint(key, *port)) out.push_back(std::move(*e));
  if (camera_head_configured(c))
    if (auto e = stream_endpoint("vision.camera.device", c.vision.camera.device))
      out.push_back(std::move(*e));
  if (fdm_configured(c))
    if (auto e = stream_endpoint("vision.fdm.device", c.vision.fdm.device))
      out.push_back(std::move(*e));
  if (c.vision.source == HeadInput::kUdp) {
    const auto prefixes = parse_ipv4_prefixes(c.vision.udp.allow_from);
    if (!prefixes) {
      NetworkEndpoint e;
      e.key = "vision.udp.allow_from";
      e.value = c.vision.udp.allow_from;
      e.problem = check_ipv4_prefixes(c.vision.udp.allow_from);
      out.push_back(std::move(e));
    } else {
      for (const Ipv4Prefix& p : *prefixes) {
        NetworkEndpoint e;
        e.key = "vision.udp.allow_from";
        e.value = c.vision.udp.allow_from;
        e.host = p.text();
        out.push_back(std::move(e));
      }
    }
  }
  if (c.ros2.enabled) {
    // The ROS 2 bridge's DDS traffic (docs/ros2.md, "Network"): its unicast peers, or the RTPS
    // discovery group of the domain (239.255.0.1, port 7400 + 250 × domain_id).
    const auto peers = c.ros2.peers == "none" ? std::optional<std::vector<Ipv4Prefix>>{}
                                              : parse_ipv4_prefixes(c.ros2.peers);
    if (peers) {
      for (const Ipv4Prefix& p : *peers) {
        NetworkEndpoint e;
        e.key = "ros2.peers";
        e.value = c.ros2.peers;
        e.host = p.text();
        out.push_back(std::move(e));
      }
    } else {
      NetworkEndpoint e;
      e.key = "ros2.peers";
      e.value = c.ros2.peers;
      e.host = "239.255.0.1";
      e.port = 7400 + 250 * c.ros2.domain_id;
      out.push_back(std::move(e));
    }
  }
  return out;
}

bool is_numeric_host(std::string_view host) {
  const std::string h(host.substr(0, host.find('/')));
  in_addr v4{};
  in6_addr v6{};
  return inet_pton(AF_INET, h.c_str(), &v4) == 1 || inet_pton(AF_INET6, h.c_str(), &v6) == 1;
}

bool is_loopback_address(std::string_view address) {
  if (const auto p = parse_ipv4_prefixes(address); p && p->size() == 1) return p->front().loopback();
  in6_addr v6{};
  const std::string a(address);
  return inet_pton(AF_INET6, a.c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

std::string render_network_dropin(const std::vector<ResolvedEndpoint>& endpoints,
                                  std::string_view config_source) {
  std::string out = fmt::format(
      "# The network of {}, for eyecontactd.service: made by `eyecontact service-network`.\n"
      "# The unit allows localhost only (IPAddressDeny=any, IPAddressAllow=localhost); these lines\n"
      "# allow exactly the addresses the configuration names. Install it as\n"
      "# /etc/systemd/system/eyecontactd.service.d/network.conf (or with `systemctl edit\n"
      "# eyecontactd`), then `systemctl daemon-reload`; make it again whenever those keys change.\n"
      "[Service]\n",
      config_source);
  std::vector<std::string> allowed;
  for (const ResolvedEndpoint& r : endpoints) {
    const NetworkEndpoint& e = r.endpoint;
    const std::string where =
        e.port ? fmt::format("{} {} (host {}, port {})", e.key, e.value, e.host, e.port)
               : fmt::format("{} {} (source {})", e.key, e.value, e.host);
    for (const std::string& a : r.addresses) {
      const std::string how = r.resolved ? fmt::format(", resolved to {}", a) : std::string();
      if (is_loopback_address(a)) {
        out += fmt::format("# {}{}: loopback, allowed by the unit\n", where, how);
      } else if (std::find(allowed.begin(), allowed.end(), a) != allowed.end()) {
        out += fmt::format("# {}{}: allowed above\n", where, how);
      } else {
        out += fmt::format("# {}{}\nIPAddressAllow={}\n", where, how, a);
        allowed.push_back(a);
      }
    }
  }
  if (endpoints.empty()) out += "# nothing on the network: no address beyond localhost is allowed\n";
  return out;
}

std::string blocked_by_ip_policy(std::string_view what) {
  return fmt::format("{}: blocked by the service's IP policy (IPAddressAllow); run `eyecontact "
                     "service-network` and install its drop-in (docs/operations.md, \"The network\")",
                     what);
}

}  // namespace eyecontact
