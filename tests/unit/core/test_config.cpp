#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "eyecontact/core/config.hpp"
#include "eyecontact/core/embedded_configs.hpp"

namespace eyecontact {
namespace {

ConfigError parse_error(const std::string& yaml) {
  try {
    parse_config(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ConfigError for:\n" << yaml;
  return ConfigError({});
}

TEST(Config, EmptyTextGivesDefaults) {
  const Config c = parse_config("", "empty.yaml");
  EXPECT_EQ(c.session.condition, Condition::M4);
  EXPECT_DOUBLE_EQ(c.loop.rate_hz, 30.0);
  EXPECT_DOUBLE_EQ(c.session.duration_s, 120.0);
}

TEST(Config, ReadsTypedValuesAndConvertsDegreesAtTheEdge) {
  const Config c = parse_config(R"(
session:
  condition: M2
  participant: P17
  duration_s: 30
loop:
  rate_hz: 60
  realtime_priority: 40
  lock_memory: true
frames:
  laser: {x_m: 0.5, y_m: -0.25, yaw_deg: 90}
sim:
  seed: 42
  situation: OFOV
)", "t.yaml");
  EXPECT_EQ(c.session.condition, Condition::M2);
  EXPECT_EQ(c.session.participant, "P17");
  EXPECT_DOUBLE_EQ(c.session.duration_s, 30.0);
  EXPECT_DOUBLE_EQ(c.loop.rate_hz, 60.0);
  EXPECT_EQ(c.loop.realtime_priority, 40);
  EXPECT_TRUE(c.loop.lock_memory);
  EXPECT_DOUBLE_EQ(c.frames.laser.x_m, 0.5);
  EXPECT_NEAR(c.frames.laser.yaw_rad, kPi / 2, 1e-12);
  EXPECT_EQ(c.sim.seed, 42u);
  EXPECT_EQ(c.sim.situation, Situation::OFOV);
}

TEST(Config, UnknownKeyNamesLineColumnAndAllowedKeys) {
  const auto e = parse_error("session:\n  condition: M1\n  duraton_s: 5\n");
  ASSERT_EQ(e.issues().size(), 1u);
  const ConfigIssue& i = e.issues()[0];
  EXPECT_EQ(i.file, "test.yaml");
  EXPECT_EQ(i.line, 3);
  EXPECT_EQ(i.column, 3);
  EXPECT_EQ(i.key, "session.duraton_s");
  EXPECT_NE(i.message.find("unknown key"), std::string::npos);
  EXPECT_NE(i.message.find("duration_s"), std::string::npos);  // the allowed keys are listed
  EXPECT_EQ(i.to_string().rfind("test.yaml:3:3: session.duraton_s: unknown key", 0), 0u)
      << i.to_string();
}

TEST(Config, UnknownSectionIsAnError) {
  const auto e = parse_error("loop:\n  rate_hz: 30\nlooop:\n  rate_hz: 30\n");
  ASSERT_EQ(e.issues().size(), 1u);
  EXPECT_EQ(e.issues()[0].key, "looop");
  EXPECT_EQ(e.issues()[0].line, 3);
  EXPECT_NE(e.issues()[0].message.find("loop"), std::string::npos);
}

TEST(Config, OutOfRangeNamesTheAllowedRange) {
  const auto e = parse_error("loop:\n  rate_hz: 5000\n");
  ASSERT_EQ(e.issues().size(), 1u);
  EXPECT_EQ(e.issues()[0].key, "loop.rate_hz");
  EXPECT_EQ(e.issues()[0].line, 2);
  EXPECT_EQ(e.issues()[0].column, 12);
  EXPECT_NE(e.issues()[0].message.find("out of range"), std::string::npos);
  EXPECT_NE(e.issues()[0].message.find("1 … 1000 Hz"), std::string::npos) << e.what();
}

TEST(Config, WrongTypesAreErrors) {
  const auto e = parse_error(
      "loop:\n  rate_hz: fast\n  realtime_priority: 1.5\n  lock_memory: maybe\n"
      "session:\n  condition: M5\n  participant: [a, b]\n");
  ASSERT_EQ(e.issues().size(), 5u) << e.what();
  EXPECT_NE(std::string(e.what()).find("'fast' is not a number"), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("'1.5' is not a whole number"), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("'maybe' is not a boolean; allowed: true, false"),
            std::string::npos);
  EXPECT_NE(std::string(e.what()).find("'M5' is not one of the allowed values: M1, M2, M3, M4"),
            std::string::npos);
  EXPECT_NE(std::string(e.what()).find("session.participant: must be a single value"),
            std::string::npos);
}

TEST(Config, SectionGivenAsValueAndValueMissing) {
  const auto e = parse_error("loop: 30\nsession:\n  participant:\n");
  ASSERT_EQ(e.issues().size(), 2u) << e.what();
  EXPECT_EQ(e.issues()[0].key, "session.participant");
  EXPECT_NE(e.issues()[0].message.find("has no value"), std::string::npos);
  EXPECT_EQ(e.issues()[1].key, "loop");
  EXPECT_NE(e.issues()[1].message.find("must be a mapping"), std::string::npos);
}

TEST(Config, YamlSyntaxErrorHasPosition) {
  const auto e = parse_error("session:\n  condition: [M1\n");
  ASSERT_EQ(e.issues().size(), 1u);
  EXPECT_GT(e.issues()[0].line, 0);
  EXPECT_NE(e.issues()[0].message.find("YAML syntax error"), std::string::npos);
}

TEST(Config, NegativeSeedAndScriptedUnknownAreRejected) {
  const auto e = parse_error("sim:\n  seed: -1\n  situation: UNKNOWN\n");
  ASSERT_EQ(e.issues().size(), 2u) << e.what();
}

TEST(Config, MissingFileIsAConfigError) {
  try {
    load_config_file("/nonexistent/eyecontact.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/eyecontact.yaml"), std::string::npos);
  }
}

TEST(Config, EmitRoundTripsEveryKey) {
  Config c = parse_config(std::string(embedded::kRobotYaml), "robot");
  c.session.log_dir = "my \"logs\": here";
  c.frames.camera.yaw_rad = deg_to_rad(-135);
  c.sim.seed = 123456789012345ull;
  const std::string text = emit_config(c);
  const Config back = parse_config(text, "emitted");
  EXPECT_EQ(emit_config(back), text);
  EXPECT_EQ(back.session.log_dir, "my \"logs\": here");
  EXPECT_NEAR(rad_to_deg(back.frames.camera.yaw_rad), -135.0, 1e-9);
  EXPECT_EQ(back.sim.seed, 123456789012345ull);
}

TEST(Config, ShippedConfigFilesAreValid) {
  EXPECT_NO_THROW(load_config_file("config/sim.yaml"));
  EXPECT_NO_THROW(load_config_file("config/eyecontact.yaml"));
  EXPECT_NO_THROW(parse_config(std::string(embedded::kSimYaml), "sim"));
}

TEST(Config, DevicePortsArePathsNoneOrTcp) {
  const Config ok = parse_config(
      "devices:\n  laser: {port: 'tcp:192.168.0.10:10940'}\n  ptu: {port: none, baud: 38400}\n",
      "t.yaml");
  EXPECT_EQ(ok.devices.laser.port, "tcp:192.168.0.10:10940");
  EXPECT_EQ(ok.devices.ptu.port, "none");
  EXPECT_EQ(ok.devices.ptu.baud, 38400);
  const auto e = parse_error("devices:\n  laser:\n    port: ttyACM0\n  ptu:\n    port: 'tcp:host:x'\n");
  ASSERT_EQ(e.issues().size(), 2u) << e.what();
  EXPECT_EQ(e.issues()[0].key, "devices.laser.port");
  EXPECT_EQ(e.issues()[0].line, 3);
  EXPECT_NE(e.issues()[0].message.find("absolute device path"), std::string::npos);
  EXPECT_EQ(e.issues()[1].key, "devices.ptu.port");
}

TEST(Config, TcpDevicePortsMustBeInRange) {
  // The port becomes an unsigned short when the link opens: 65536 must not wrap to 0.
  for (const char* bad : {"tcp:h:0", "tcp:h:65536", "tcp:h:99999999999", "tcp:h:", "tcp::80", ""}) {
    EXPECT_FALSE(check_device_port(bad).empty()) << bad;
  }
  for (const char* good : {"tcp:h:1", "tcp:192.168.0.10:65535", "/dev/ttyACM0", "none"}) {
    EXPECT_EQ(check_device_port(good), "") << good;
  }
  const auto e = parse_error("devices:\n  laser:\n    port: 'tcp:10.0.0.2:70000'\n");
  ASSERT_EQ(e.issues().size(), 1u) << e.what();
  EXPECT_EQ(e.issues()[0].key, "devices.laser.port");
  EXPECT_EQ(e.issues()[0].line, 3);
  EXPECT_NE(e.issues()[0].message.find("1-65535"), std::string::npos) << e.what();
}

TEST(Config, BodyAndSimSections) {
  const Config c = parse_config(
      "body:\n  particles: 500\n  max_turn_rate_deg_s: 90\nsim:\n  person: {x_m: 2, y_m: 0.5, "
      "yaw_deg: -90}\n",
      "t.yaml");
  EXPECT_EQ(c.body.particles, 500);
  EXPECT_NEAR(c.body.max_turn_rate_rad_s, kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(c.sim.person.x_m, 2.0);
  EXPECT_NEAR(c.sim.person.yaw_rad, -kPi / 2, 1e-12);
  const auto e = parse_error("body:\n  max_tracks: 3\n");
  EXPECT_NE(e.issues()[0].message.find("1 … 2"), std::string::npos) << e.what();
}

TEST(Config, NamesRoundTrip) {
  for (auto c : {Condition::M1, Condition::M2, Condition::M3, Condition::M4})
    EXPECT_EQ(parse_condition(to_string(c)), c);
  for (auto s : {Situation::CFOV, Situation::NPFOV, Situation::FPFOV, Situation::OFOV,
                 Situation::UNKNOWN})
    EXPECT_EQ(parse_situation(to_string(s)), s);
  EXPECT_FALSE(parse_condition("m1").has_value());
}

}  // namespace
}  // namespace eyecontact

namespace eyecontact {
namespace {

TEST(ConsoleBind, PortAloneBindsLoopbackAndAnAddressIsTakenAsGiven) {
  const auto p = parse_console_bind("8080");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->address, "127.0.0.1");
  EXPECT_EQ(p->port, 8080);
  const auto a = parse_console_bind("0.0.0.0:0");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->address, "0.0.0.0");
  EXPECT_EQ(a->port, 0);
  for (const char* bad : {"", ":", "80a", "65536", "localhost:80", "1.2.3:80", "1.2.3.4:", "-1",
                          "1.2.3.4:123456", "256.1.1.1:80"})
    EXPECT_FALSE(parse_console_bind(bad)) << bad;
  EXPECT_EQ(check_console_bind("none"), "");
  EXPECT_NE(check_console_bind("x").find("ADDRESS:PORT"), std::string::npos);
}

TEST(ConsoleBind, IsOffByDefaultAndABadValueNamesFileLineKeyAndTheAllowedValues) {
  EXPECT_EQ(Config{}.console.bind, "none");
  EXPECT_EQ(parse_config("console:\n  bind: 127.0.0.1:8080\n", "c.yaml").console.bind,
            "127.0.0.1:8080");
  try {
    parse_config("console:\n  bind: everywhere\n", "c.yaml");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    const ConfigIssue& i = e.issues()[0];
    EXPECT_EQ(i.file, "c.yaml");
    EXPECT_EQ(i.line, 2);
    EXPECT_EQ(i.key, "console.bind");
    EXPECT_NE(i.message.find("allowed: none, PORT or ADDRESS:PORT"), std::string::npos)
        << i.message;
  }
}

}  // namespace
}  // namespace eyecontact
