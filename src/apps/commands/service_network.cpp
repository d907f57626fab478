// `eyecontact service-network [--config FILE] [--output FILE]`: the systemd drop-in that lets
// eyecontactd.service reach exactly the network the configuration names (core/service_network.hpp):
// IPAddressAllow= for the laser's or PTU's tcp:HOST:PORT, the camera URLs and the UDP trackers
// (vision.udp.allow_from). Host names are resolved now, since IPAddressAllow= takes addresses
// only; a name that does not resolve is refused. Exit 0 ok, 1 an endpoint cannot be allowed,
// 78 a config error.

#include <netdb.h>
#include <sys/socket.h>

#include <algorithm>
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "eyecontact/core/exit_code.hpp"
#include "eyecontact/core/service_network.hpp"
#include "registry.hpp"
#include "tool_config.hpp"

namespace {

struct ServiceNetworkOptions {
  std::string config;
  std::string output;
};

// The addresses `host` stands for; empty with `error` set when it does not resolve.
std::vector<std::string> resolve(const std::string& host, std::string& error) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), nullptr, &hints, &found);
  std::vector<std::string> out;
  if (rc != 0) {
    error = ::gai_strerror(rc);
    return out;
  }
  for (const addrinfo* a = found; a != nullptr; a = a->ai_next) {
    char text[NI_MAXHOST];
    if (::getnameinfo(a->ai_addr, a->ai_addrlen, text, sizeof text, nullptr, 0, NI_NUMERICHOST) ==
        0) {
      if (std::find(out.begin(), out.end(), text) == out.end()) out.emplace_back(text);
    }
  }
  ::freeaddrinfo(found);
  return out;
}

int run_service_network(const ServiceNetworkOptions& o) {
  const auto config = eyecontact::apps::load_tool_config(o.config);
  if (!config) return eyecontact::kExitConfig;
  std::vector<eyecontact::ResolvedEndpoint> resolved;
  int failures = 0;
  for (eyecontact::NetworkEndpoint& e : eyecontact::network_endpoints(*config)) {
    if (!e.problem.empty()) {
      std::cerr << fmt::format("eyecontact service-network: {} '{}': {}\n", e.key, e.value,
                               e.problem);
      ++failures;
      continue;
    }
    eyecontact::ResolvedEndpoint r;
    if (eyecontact::is_numeric_host(e.host)) {
      r.addresses = {e.host};
    } else {
      std::string error;
      r.addresses = resolve(e.host, error);
      r.resolved = true;
      if (r.addresses.empty()) {
        std::cerr << fmt::format(
            "eyecontact service-network: {} '{}': the host name '{}' does not resolve ({}); "
            "IPAddressAllow= takes addresses only: write the address into the config, or run "
            "this where the name resolves\n",
            e.key, e.value, e.host, error);
        ++failures;
        continue;
      }
    }
    r.endpoint = std::move(e);
    resolved.push_back(std::move(r));
  }
  if (failures > 0) return eyecontact::kExitFailure;
  const std::string source = o.config.empty() ? std::string("the built-in robot config") : o.config;
  const std::string text = eyecontact::render_network_dropin(resolved, source);
  if (o.output.empty()) {
    std::cout << text;
    return 0;
  }
  std::ofstream out(o.output);
  out << text;
  if (!out.flush()) {
    std::cerr << "eyecontact service-network: cannot write " << o.output << "\n";
    return eyecontact::kExitFailure;
  }
  return 0;
}

}  // namespace

EYECONTACT_COMMAND(add_service_network) {
  static ServiceNetworkOptions o;
  auto* cmd = root.add_subcommand(
      "service-network",
      "print the systemd drop-in (IPAddressAllow=) for the network the config names");
  cmd->add_option("--config", o.config, "config file (default: the built-in robot config)");
  cmd->add_option("--output", o.output,
                  "write it to this file (e.g. /etc/systemd/system/eyecontactd.service.d/"
                  "network.conf) instead of standard output");
  cmd->callback([&ctx] { ctx.exit_code = run_service_network(o); });
}
