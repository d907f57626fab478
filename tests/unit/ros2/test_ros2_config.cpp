// ros2.* keys: defaults, values, and errors that name the file, line, key and what is allowed.
#include <gtest/gtest.h>

#include "eyecontact/core/config.hpp"

namespace eyecontact {
namespace {

ConfigIssue only_issue(const std::string& yaml) {
  try {
    parse_config(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.issues().size(), 1U) << e.what();
    if (!e.issues().empty()) return e.issues()[0];
  }
  ADD_FAILURE() << "expected one ConfigIssue for:\n" << yaml;
  return {};
}

TEST(Ros2Config, OffByDefault) {
  const Config c = parse_config("", "test.yaml");
  EXPECT_FALSE(c.ros2.enabled);
  EXPECT_EQ(c.ros2.domain_id, 0);
  EXPECT_EQ(c.ros2.name_space, "/");
  EXPECT_EQ(c.ros2.interface, "auto");
  EXPECT_EQ(c.ros2.peers, "none");
}

TEST(Ros2Config, Values) {
  const Config c = parse_config(
      "ros2:\n  enabled: true\n  domain_id: 42\n  namespace: /lab/robot_1\n  interface: eth0\n"
      "  peers: 10.0.0.7, 10.0.0.8\nvision:\n  source: ros2\n",
      "test.yaml");
  EXPECT_TRUE(c.ros2.enabled);
  EXPECT_EQ(c.ros2.domain_id, 42);
  EXPECT_EQ(c.ros2.name_space, "/lab/robot_1");
  EXPECT_EQ(c.ros2.interface, "eth0");
  EXPECT_EQ(c.ros2.peers, "10.0.0.7, 10.0.0.8");
  EXPECT_EQ(c.vision.source, HeadInput::kRos2);
  EXPECT_EQ(parse_config("ros2:\n  interface: 192.168.1.2\n", "t").ros2.interface, "192.168.1.2");
}

TEST(Ros2Config, ErrorsNameFileLineKeyAndAllowed) {
  ConfigIssue i = only_issue("ros2:\n  enabled: true\n  domain_id: 233\n");
  EXPECT_EQ(i.file, "test.yaml");
  EXPECT_EQ(i.line, 3);
  EXPECT_EQ(i.key, "ros2.domain_id");
  EXPECT_NE(i.message.find("0 … 232"), std::string::npos) << i.message;
  i = only_issue("ros2:\n  namespace: robot1\n");
  EXPECT_EQ(i.key, "ros2.namespace");
  EXPECT_EQ(i.line, 2);
  EXPECT_NE(i.message.find("allowed: / or /NAME"), std::string::npos) << i.message;
  for (const char* bad : {"/robot1/", "/1robot", "/ro-bot", "//x"})
    EXPECT_EQ(only_issue(std::string("ros2:\n  namespace: \"") + bad + "\"\n").key,
              "ros2.namespace")
        << bad;
  i = only_issue("ros2:\n  peers: 10.0.0.0/24\n");
  EXPECT_EQ(i.key, "ros2.peers");
  EXPECT_NE(i.message.find("allowed: none (multicast discovery) or IPv4 addresses"),
            std::string::npos);
  i = only_issue("ros2:\n  interface: \"eth 0\"\n");
  EXPECT_EQ(i.key, "ros2.interface");
  EXPECT_NE(i.message.find("allowed: auto"), std::string::npos);
  i = only_issue("ros2:\n  enabled: yes please\n");
  EXPECT_EQ(i.key, "ros2.enabled");
  i = only_issue("ros2:\n  domian_id: 1\n");
  EXPECT_EQ(i.key, "ros2.domian_id");
  EXPECT_NE(i.message.find("domain_id"), std::string::npos);
  i = only_issue("vision:\n  source: dds\n");
  EXPECT_NE(i.message.find("ros2"), std::string::npos) << i.message;
}

TEST(Ros2Config, WrittenBackAsRead) {
  Config c;
  c.ros2.enabled = true;
  c.ros2.domain_id = 7;
  c.ros2.name_space = "/r";
  c.ros2.peers = "127.0.0.1";
  const Config back = parse_config(emit_config(c), "emitted");
  EXPECT_TRUE(back.ros2.enabled);
  EXPECT_EQ(back.ros2.domain_id, 7);
  EXPECT_EQ(back.ros2.name_space, "/r");
  EXPECT_EQ(back.ros2.peers, "127.0.0.1");
}

}  // namespace
}  // namespace eyecontact

#include "eyecontact/core/service_network.hpp"

namespace eyecontact {
namespace {

TEST(Ros2ServiceNetwork, AllowedOnlyWhenEnabled) {
  Config c;
  c.ros2.peers = "10.0.0.7";
  EXPECT_TRUE(network_endpoints(c).empty());  // off: nothing DDS, nothing allowed
  c.ros2.enabled = true;
  auto e = network_endpoints(c);
  ASSERT_EQ(e.size(), 1U);
  EXPECT_EQ(e[0].key, "ros2.peers");
  EXPECT_EQ(e[0].host, "10.0.0.7");
  c.ros2.peers = "127.0.0.1, 10.0.0.8";
  e = network_endpoints(c);
  ASSERT_EQ(e.size(), 2U);
  EXPECT_EQ(e[1].host, "10.0.0.8");
  std::vector<ResolvedEndpoint> r;
  for (const auto& x : e) r.push_back({x, {x.host}, false});
  const std::string dropin = render_network_dropin(r, "test.yaml");
  EXPECT_NE(dropin.find("IPAddressAllow=10.0.0.8\n"), std::string::npos) << dropin;
  EXPECT_EQ(dropin.find("IPAddressAllow=127.0.0.1"), std::string::npos) << dropin;
  c.ros2.peers = "none";
  c.ros2.domain_id = 2;
  e = network_endpoints(c);
  ASSERT_EQ(e.size(), 1U);
  EXPECT_EQ(e[0].host, "239.255.0.1");
  EXPECT_EQ(e[0].port, 7900);
}

}  // namespace
}  // namespace eyecontact
