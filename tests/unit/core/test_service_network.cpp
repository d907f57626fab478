// The network a config names (core/service_network.hpp): which endpoints, and the systemd drop-in
// that allows exactly their addresses. The drop-ins written here are also checked with the unit
// by `systemd-analyze verify` (tests/integration/CMakeLists.txt, systemd_unit_network_dropins).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "eyecontact/core/config.hpp"
#include "eyecontact/core/service_network.hpp"

namespace eyecontact {
namespace {

// The IPAddressAllow= values of a drop-in, in order.
std::vector<std::string> allow_lines(const std::string& dropin) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < dropin.size()) {
    const std::size_t end = std::min(dropin.find('\n', i), dropin.size());
    const std::string line = dropin.substr(i, end - i);
    if (line.rfind("IPAddressAllow=", 0) == 0) out.push_back(line.substr(15));
    i = end + 1;
  }
  return out;
}

// Every endpoint of `yaml`'s config, numeric hosts taken as they are (no resolver here).
std::string dropin_of(const std::string& yaml) {
  std::vector<ResolvedEndpoint> r;
  for (NetworkEndpoint& e : network_endpoints(parse_config(yaml, "lab.yaml"))) {
    EXPECT_TRUE(e.problem.empty()) << e.key << ": " << e.problem;
    EXPECT_TRUE(is_numeric_host(e.host)) << e.host;
    r.push_back({e, {e.host}, false});
  }
  return render_network_dropin(r, "lab.yaml");
}

TEST(ServiceNetwork, NothingNetworkedGivesAServiceSectionWithoutAllowLines) {
  // The robot's shipped config: serial devices, a V4L2 camera, no FDM.
  const Config c = parse_config("", "robot.yaml");
  EXPECT_TRUE(network_endpoints(c).empty());
  const std::string d = render_network_dropin({}, "robot.yaml");
  EXPECT_NE(d.find("\n[Service]\n"), std::string::npos) << d;
  EXPECT_TRUE(allow_lines(d).empty()) << d;
  EXPECT_NE(d.find("nothing on the network"), std::string::npos) << d;
}

TEST(ServiceNetwork, ATcpLaserIsAllowedByItsAddress) {
  const std::string yaml = "devices: {laser: {port: 'tcp:10.0.0.5:10940'}}\n";
  const auto e = network_endpoints(parse_config(yaml, "lab.yaml"));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].key, "devices.laser.port");
  EXPECT_EQ(e[0].host, "10.0.0.5");
  EXPECT_EQ(e[0].port, 10940);
  const std::string d = dropin_of(yaml);
  EXPECT_EQ(allow_lines(d), std::vector<std::string>{"10.0.0.5"}) << d;
  EXPECT_NE(d.find("# devices.laser.port tcp:10.0.0.5:10940 (host 10.0.0.5, port 10940)\n"
                   "IPAddressAllow=10.0.0.5\n"),
            std::string::npos)
      << d;
}

TEST(ServiceNetwork, CameraUrlsWithAndWithoutPortAndTheForeheadCamera) {
  const std::string yaml =
      "vision:\n"
      "  camera: {device: 'http://admin:secret@192.168.1.20:8080/video.mjpg'}\n"
      "  fdm: {device: 'rtsp://192.168.1.21/stream1'}\n";
  const auto e = network_endpoints(parse_config(yaml, "lab.yaml"));
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].key, "vision.camera.device");
  EXPECT_EQ(e[0].host, "192.168.1.20");  // user:password@ is not the host
  EXPECT_EQ(e[0].port, 8080);
  EXPECT_EQ(e[1].key, "vision.fdm.device");
  EXPECT_EQ(e[1].host, "192.168.1.21");
  EXPECT_EQ(e[1].port, 554);  // rtsp's own port
  EXPECT_EQ(allow_lines(dropin_of(yaml)), (std::vector<std::string>{"192.168.1.20", "192.168.1.21"}));
  // http without a port is port 80; an IPv6 address in brackets loses them.
  EXPECT_EQ(stream_endpoint("k", "http://10.1.2.3/cam")->port, 80);
  const auto v6 = stream_endpoint("k", "rtsp://[fd00::7]:8554/s");
  EXPECT_EQ(v6->host, "fd00::7");
  EXPECT_EQ(v6->port, 8554);
  // Not URLs: devices and files are no endpoints; a URL without host is a problem, not a guess.
  EXPECT_FALSE(stream_endpoint("k", "/dev/video0"));
  EXPECT_FALSE(stream_endpoint("k", "clip.mp4"));
  EXPECT_FALSE(stream_endpoint("k", "http:///video")->problem.empty());
  EXPECT_FALSE(stream_endpoint("k", "tcp://10.0.0.9")->problem.empty());  // tcp:// needs a port
}

TEST(ServiceNetwork, ACameraThatDoesNotRunIsNoEndpoint) {
  // vision.source udp: the camera URL is not opened, so it is not allowed either.
  const auto e = network_endpoints(parse_config(
      "vision: {source: udp, camera: {device: 'http://10.0.0.9/v'}}\n", "lab.yaml"));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].key, "vision.udp.allow_from");
}

TEST(ServiceNetwork, UdpTrackersAreAllowedAsSourcesAndLoopbackIsLeftToTheUnit) {
  const std::string yaml =
      "vision: {source: udp, udp: {bind: 0.0.0.0, allow_from: '127.0.0.1, 10.0.0.7, "
      "192.168.2.0/24'}}\n";
  const auto e = network_endpoints(parse_config(yaml, "lab.yaml"));
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].host, "127.0.0.1");
  EXPECT_EQ(e[0].port, 0);
  const std::string d = dropin_of(yaml);
  EXPECT_EQ(allow_lines(d), (std::vector<std::string>{"10.0.0.7", "192.168.2.0/24"})) << d;
  EXPECT_NE(d.find("192.168.2.0/24 (source 127.0.0.1): loopback, allowed by the unit"),
            std::string::npos)
      << d;
  // The default: loopback only, so no line.
  EXPECT_TRUE(allow_lines(dropin_of("vision: {source: udp}\n")).empty());
}

TEST(ServiceNetwork, OneAddressNamedTwiceIsAllowedOnce) {
  const std::string yaml =
      "devices: {laser: {port: 'tcp:10.0.0.5:10940'}, ptu: {port: 'tcp:10.0.0.5:4000'}}\n";
  const std::string d = dropin_of(yaml);
  EXPECT_EQ(allow_lines(d), std::vector<std::string>{"10.0.0.5"}) << d;
  EXPECT_NE(d.find("devices.ptu.port tcp:10.0.0.5:4000 (host 10.0.0.5, port 4000): allowed above"),
            std::string::npos)
      << d;
}

TEST(ServiceNetwork, ResolvedNamesSayWhatTheyResolvedTo) {
  NetworkEndpoint e;
  e.key = "vision.camera.device";
  e.value = "http://cam.lab:8080/v";
  e.host = "cam.lab";
  e.port = 8080;
  const std::string d = render_network_dropin({{e, {"10.0.0.9", "fd00::9"}, true}}, "lab.yaml");
  EXPECT_EQ(allow_lines(d), (std::vector<std::string>{"10.0.0.9", "fd00::9"})) << d;
  EXPECT_NE(d.find("resolved to 10.0.0.9"), std::string::npos) << d;
  EXPECT_FALSE(is_numeric_host("cam.lab"));
  EXPECT_TRUE(is_numeric_host("fd00::9"));
  EXPECT_TRUE(is_loopback_address("::1"));
  EXPECT_TRUE(is_loopback_address("127.0.0.0/8"));
  EXPECT_FALSE(is_loopback_address("10.0.0.9"));
}

TEST(ServiceNetwork, AllowFromIsValidatedLikeEveryKey) {
  try {
    parse_config("vision:\n  udp:\n    allow_from: 10.0.0.300\n", "lab.yaml");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& err) {
    ASSERT_EQ(err.issues().size(), 1u);
    const std::string text = err.issues()[0].to_string();
    EXPECT_NE(text.find("lab.yaml:3:"), std::string::npos) << text;
    EXPECT_NE(text.find("vision.udp.allow_from"), std::string::npos) << text;
    EXPECT_NE(text.find("allowed: IPv4 addresses or prefixes"), std::string::npos) << text;
  }
  for (const char* bad : {"", "10.0.0.1/33", "10.0.0.1,", "cam.lab", "10.0.0.0/"})
    EXPECT_FALSE(parse_ipv4_prefixes(bad)) << bad;
  const auto p = parse_ipv4_prefixes("10.0.0.7 , 192.168.2.0/24");
  ASSERT_TRUE(p);
  ASSERT_EQ(p->size(), 2u);
  EXPECT_TRUE((*p)[1].contains(0xC0A80263u));   // 192.168.2.99
  EXPECT_FALSE((*p)[1].contains(0xC0A80363u));  // 192.168.3.99
  EXPECT_EQ((*p)[1].text(), "192.168.2.0/24");
}

TEST(ServiceNetwork, ThePolicyMessageNamesTheSettingAndTheCommand) {
  const std::string m = blocked_by_ip_policy("connect to 10.0.0.5:10940");
  EXPECT_EQ(m.rfind("connect to 10.0.0.5:10940: blocked by the service's IP policy "
                    "(IPAddressAllow); run `eyecontact service-network`",
                    0),
            0u)
      << m;
}

}  // namespace
}  // namespace eyecontact
