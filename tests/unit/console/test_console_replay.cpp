#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "eyecontact/console/replay.hpp"

namespace eyecontact::console {
namespace {

using namespace std::chrono_literals;

constexpr const char* kSession =
    R"({"t":0,"type":"session_start","condition":"M4","participant":"P1","session":"S7","sim":true}
{"t":0.04,"type":"state","from":"IDLE","to":"OBSERVE"}
{"t":1.0,"type":"situation","situation":"NPFOV","alpha_deg":40,"beta_deg":2,"theta_deg":150}
{"t":1.1,"type":"body","id":3,"x":1.2,"y":0.1,"theta_deg":178,"distance":1.2,"confidence":0.8,"target":false}
{"t":1.1,"type":"body","id":4,"x":2.0,"y":-1,"theta_deg":10,"distance":2.2,"confidence":0.7,"target":true}
{"t":1.2,"type":"body","id":4,"x":2.1,"y":-1,"theta_deg":12,"distance":2.3,"confidence":0.7,"target":true}
{"t":60.0,"type":"state","from":"OBSERVE","to":"ACT"}
{"t":60.0,"type":"action","action":"HT","phase":"start","seq":1,"pan_deg":20,"speed_deg_s":120}
{"t":60.5,"type":"ptu","pan_deg":20.5,"tilt_deg":0,"moving":true}
{"t":61.0,"type":"fault","device":"laser","what":"unplugged","recovered":false}
{"t":61.0,"type":"hold","phase":"start","devices":["laser"]}
{"t":62.0,"type":"fault","device":"laser","what":"unplugged","recovered":true,"down_s":1}
{"t":62.0,"type":"hold","phase":"end","held_s":1}
{"t":63.0,"type":"action","action":"HT","phase":"end","seq":1,"reason":"done"}
{"t":63.0,"type":"state","from":"ACT","to":"WAIT_RESPONSE"}
)";

TEST(ReplayTimeline, FoldsTheRecordsUpToATimeIntoTheLiveSnapshot) {
  const ReplayTimeline tl = ReplayTimeline::parse(kSession);
  EXPECT_EQ(tl.records().size(), 15u);
  EXPECT_EQ(tl.skipped_lines(), 0u);
  EXPECT_DOUBLE_EQ(tl.duration_s(), 63.0);
  EXPECT_TRUE(tl.sim());
  EXPECT_EQ(tl.session(), "S7");

  ConsoleSnapshot s = tl.state_at(0.5);
  EXPECT_EQ(s.fsm_state.view(), "OBSERVE");
  EXPECT_FALSE(s.have_situation);
  s = tl.state_at(1.15);
  EXPECT_EQ(s.situation.recognised, Situation::NPFOV);
  EXPECT_NEAR(s.situation.alpha_rad, deg_to_rad(40.0), 1e-12);
  ASSERT_EQ(s.bodies.count, 2);
  EXPECT_EQ(s.bodies.bodies[0].id, 4u);  // the target first, as live
  EXPECT_DOUBLE_EQ(s.t_s, 1.15);
  s = tl.state_at(1.2);
  ASSERT_EQ(s.bodies.count, 1);  // the newer scan saw one person
  EXPECT_DOUBLE_EQ(s.bodies.bodies[0].pose.x_m, 2.1);
  s = tl.state_at(61.5);
  EXPECT_EQ(s.fsm_state.view(), "ACT");
  EXPECT_TRUE(s.action_running);
  EXPECT_EQ(s.action.view(), "HT");
  EXPECT_TRUE(s.holding);
  EXPECT_FALSE(s.devices[0].up);
  EXPECT_EQ(s.devices[0].downs, 1u);
  EXPECT_NEAR(s.ptu.pan_rad, deg_to_rad(20.5), 1e-12);
  s = tl.state_at(100.0);
  EXPECT_EQ(s.fsm_state.view(), "WAIT_RESPONSE");
  EXPECT_FALSE(s.action_running);
  EXPECT_FALSE(s.holding);
  EXPECT_TRUE(s.devices[0].up);
}

TEST(ReplayTimeline, ATruncatedOrDamagedFileLosesOnlyItsBadLines) {
  std::string text = kSession;
  text.insert(text.find("{\"t\":60.0"), "garbage line\n{\"type\":\"state\"}\n[1,2]\n");
  text += R"({"t":64.0,"type":"state","from":"WAIT_RESPONSE","to":"AWA)";  // killed mid-line
  const ReplayTimeline tl = ReplayTimeline::parse(text);
  EXPECT_EQ(tl.records().size(), 15u);
  EXPECT_EQ(tl.skipped_lines(), 4u);
  EXPECT_EQ(tl.state_at(1000).fsm_state.view(), "WAIT_RESPONSE");
  EXPECT_TRUE(ReplayTimeline::parse("").records().empty());
  EXPECT_THROW(ReplayTimeline::load("/nonexistent-session"), std::runtime_error);
}

// A name cut to the snapshot's 24 bytes inside a UTF-8 character (a hostile or damaged record)
// still gives JSON the page can read.
TEST(ReplayTimeline, ANameCutInsideACharacterStillGivesValidJson) {
  const ReplayTimeline tl = ReplayTimeline::parse(
      "{\"t\":1,\"type\":\"state\",\"from\":\"IDLE\",\"to\":\"x\u00c4\u00c4\u00c4\u00c4\u00c4\u00c4"
      "\u00c4\u00c4\u00c4\u00c4\u00c4\u00c4\u00c4\u00c4\"}\n");
  ASSERT_EQ(tl.records().size(), 1u);
  const std::string j = snapshot_json(tl.state_at(2.0));
  EXPECT_TRUE(nlohmann::json::accept(j)) << j;
}

TEST(ReplayFeed, PlaysPausesSeeksAndStopsAtTheEnd) {
  ReplayFeed feed(ReplayTimeline::parse(kSession), ConsoleScene{});
  EXPECT_NE(feed.scene().find("\"replay\":{\"duration_s\":63.000"), std::string::npos);
  std::string snap;
  std::vector<std::string> recs;
  Nanos now{0};
  ASSERT_TRUE(feed.poll(now, snap, recs));  // the first snapshot, at 0
  EXPECT_EQ(nlohmann::json::parse(snap)["replay"]["playing"], true);
  recs.clear();
  now += 2s;  // two seconds at 1x: the records up to 2 s
  ASSERT_TRUE(feed.poll(now, snap, recs));
  EXPECT_DOUBLE_EQ(feed.t_s(), 2.0);
  EXPECT_EQ(recs.size(), 6u);
  EXPECT_EQ(nlohmann::json::parse(snap)["situation"]["situation"], "NPFOV");

  std::string why;
  EXPECT_FALSE(feed.request_override(OverrideAction::kNext, &why));
  EXPECT_NE(why.find("replay"), std::string::npos);

  ReplayControl c;
  c.t_s = 61.5;
  c.playing = false;
  ASSERT_TRUE(feed.replay_control(c, now, nullptr));
  recs.clear();
  now += 5s;  // paused: time stands
  ASSERT_TRUE(feed.poll(now, snap, recs));
  EXPECT_DOUBLE_EQ(feed.t_s(), 61.5);
  ASSERT_FALSE(recs.empty());
  EXPECT_EQ(recs.front(), "{\"type\":\"reset\"}");  // the clients' timelines start again
  const auto j = nlohmann::json::parse(snap);
  EXPECT_EQ(j["fsm"]["state"], "ACT");
  EXPECT_EQ(j["action"]["action"], "HT");
  EXPECT_TRUE(j["fsm"]["holding"].get<bool>());
  recs.clear();
  EXPECT_FALSE(feed.poll(now + 1s, snap, recs));  // nothing new while paused

  c = ReplayControl{};
  c.playing = true;
  c.speed = 10.0;
  feed.replay_control(c, now, nullptr);
  feed.poll(now + 1s, snap, recs);  // 10 s of session time: past the end, paused there
  EXPECT_DOUBLE_EQ(feed.t_s(), 63.0);
  EXPECT_FALSE(feed.playing());
  EXPECT_EQ(nlohmann::json::parse(snap)["fsm"]["state"], "WAIT_RESPONSE");
}

}  // namespace
}  // namespace eyecontact::console

#include "eyecontact/devices/scip/reply_encoder.hpp"
#include "eyecontact/devices/scip/status.hpp"

namespace eyecontact::console {
namespace {

// Two scans of steps 384-386 (straight ahead and the next two to the left), 1 m and 2 m, arriving
// 0.1 s and 0.2 s after the session's origin, the second in two reads: the room view's points at
// the times of laser.scip.times, on the session's clock.
TEST(ReplayScans, DecodesTheCaptureAndTimesEachScanByItsLastRead) {
  std::string scip, times;
  const std::int64_t origin = 5'000'000'000;
  const std::uint16_t near_values[] = {1000, 1000, 1000};
  const std::uint16_t far_values[] = {2000, 2000, 2000};
  scip::append_simple_reply(scip, "MD0384038601000", scip::kStatusOk);
  scip::append_scan_reply(scip, scip::scan_block_echo("MD0384038601000", 0), scip::kStatusScanData,
                          100, near_values, 3);
  times += "0 " + std::to_string(origin + 100'000'000) + "\n";
  const std::size_t second = scip.size();
  scip::append_scan_reply(scip, scip::scan_block_echo("MD0384038601000", 0), scip::kStatusScanData,
                          200, far_values, 3);
  times += std::to_string(second) + " " + std::to_string(origin + 150'000'000) + "\n";
  times += std::to_string(second + 10) + " " + std::to_string(origin + 200'000'000) + "\n";
  times += "garbage line\n";
  const ReplayScans s = ReplayScans::parse(scip, times, origin, LaserGeometry(Pose2{0.5, 0.0, 0.0}));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.at(0.05), nullptr);  // before the first scan
  const ConsolePoints* a = s.at(0.15);
  ASSERT_NE(a, nullptr);
  ASSERT_EQ(a->count, 3);
  EXPECT_NEAR(a->x_m[0], 1.5, 1e-5);  // step 384: straight ahead of a laser at x = 0.5 m
  EXPECT_NEAR(a->y_m[0], 0.0, 1e-5);
  EXPECT_NEAR(a->y_m[1], std::sin(2 * kPi / 1024), 1e-5);  // step 385: 1/1024 turn to the left
  const ConsolePoints* b = s.at(0.25);
  ASSERT_NE(b, nullptr);
  EXPECT_NEAR(b->x_m[0], 2.5, 1e-5);  // the second scan, complete with its last read at 0.2 s
  EXPECT_EQ(s.at(5.0), nullptr);      // older than 1 s: no points rather than stale ones
  EXPECT_EQ(ReplayScans::parse(scip.substr(0, second + 30), times, origin, LaserGeometry()).size(), 1u);
  std::string note;
  EXPECT_EQ(ReplayScans::load("/nonexistent", origin, LaserGeometry(), &note).size(), 0u);
  EXPECT_NE(note.find("no laser.scip"), std::string::npos);
}

}  // namespace
}  // namespace eyecontact::console
