#include "eyecontact/ros2/bridge.hpp"

#include <pthread.h>

#include <stdexcept>

#include <dds/dds.h>
#include <fmt/format.h>

#include "eyecontact/core/logging.hpp"
// Generated at build time by Cyclone DDS's idlc from ros2/idl/ (src/ros2/CMakeLists.txt).
#include "eyecontact_msgs/msg/Action.h"
#include "eyecontact_msgs/msg/Body.h"
#include "eyecontact_msgs/msg/Episode.h"
#include "eyecontact_msgs/msg/HeadPose.h"
#include "eyecontact_msgs/msg/Override.h"
#include "eyecontact_msgs/msg/Situation.h"
#include "eyecontact_msgs/msg/State.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "sensor_msgs/msg/LaserScan.h"
#include "tf2_msgs/msg/TFMessage.h"

namespace eyecontact::ros2 {
namespace {

constexpr auto kWake = std::chrono::milliseconds(10);  // longest sleep: subscriptions' latency

char* c_str(const std::string& s) { return const_cast<char*>(s.c_str()); }

void fill(builtin_interfaces_msg_dds__Time_& out, const Time& t) {
  out.sec = t.sec;
  out.nanosec = t.nanosec;
}
void fill(std_msgs_msg_dds__Header_& out, const Header& h) {
  fill(out.stamp, h.stamp);
  out.frame_id = c_str(h.frame_id);
}
void fill(geometry_msgs_msg_dds__Pose_& out, const Pose& p) {
  out.position = {p.position.x, p.position.y, p.position.z};
  out.orientation = {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w};
}

dds_entity_t check(dds_entity_t e, const char* what) {
  if (e < 0) throw std::runtime_error(fmt::format("{}: {}", what, dds_strretcode(e)));
  return e;
}

}  // namespace

std::string cyclone_config(const Ros2Config& c) {
  std::string xml = "<CycloneDDS><Domain Id=\"any\"><General><Interfaces>";
  if (c.interface == "auto") {
    xml += "<NetworkInterface autodetermine=\"true\"/>";
  } else if (!parse_ipv4_prefixes(c.interface)) {
    xml += fmt::format("<NetworkInterface name=\"{}\"/>", c.interface);
  } else {
    xml += fmt::format("<NetworkInterface address=\"{}\"/>", c.interface);
  }
  xml += "</Interfaces>";
  const bool unicast = c.peers != "none";
  if (unicast) xml += "<AllowMulticast>false</AllowMulticast>";
  xml += "</General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>";
  if (unicast) {
    xml += "<Peers>";
    if (const auto peers = parse_ipv4_prefixes(c.peers))
      for (const Ipv4Prefix& p : *peers) xml += fmt::format("<Peer address=\"{}\"/>", p.text());
    xml += "</Peers>";
  }
  xml += "</Discovery></Domain></CycloneDDS>";
  return xml;
}

struct Bridge::Dds {
  dds_entity_t domain = 0, participant = 0;
  dds_entity_t scan = 0, tf = 0, body = 0, head = 0, situation = 0, state = 0, action = 0,
               episode = 0;
  dds_entity_t override_in = 0, pose_in = 0;
  ~Dds() {
    if (domain > 0) dds_delete(domain);  // and everything in it
  }
};

Bridge::Bridge(BridgeOptions options, Ros2Link& link, const Clock& session_clock)
    : options_(std::move(options)), link_(link), clock_(session_clock), dds_(std::make_unique<Dds>()) {
  const Ros2Config& c = options_.config;
  const auto domain_id = static_cast<dds_domainid_t>(c.domain_id);
  dds_->domain = check(dds_create_domain(domain_id, cyclone_config(c).c_str()),
                       "ros2: dds_create_domain");
  dds_->participant = check(dds_create_participant(domain_id, nullptr, nullptr),
                            "ros2: dds_create_participant");
  // ROS 2's QoS profiles: the default (reliable, volatile, keep last 10) and sensor data (best
  // effort, volatile, keep last 5); /tf as tf2_ros's broadcaster (reliable, keep last 100).
  dds_qos_t* reliable = dds_create_qos();
  dds_qset_reliability(reliable, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(reliable, DDS_DURABILITY_VOLATILE);
  dds_qset_history(reliable, DDS_HISTORY_KEEP_LAST, 10);
  dds_qos_t* sensor = dds_create_qos();
  dds_qset_reliability(sensor, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(sensor, DDS_DURABILITY_VOLATILE);
  dds_qset_history(sensor, DDS_HISTORY_KEEP_LAST, 5);
  dds_qos_t* tf = dds_create_qos();
  dds_qset_reliability(tf, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(tf, DDS_DURABILITY_VOLATILE);
  dds_qset_history(tf, DDS_HISTORY_KEEP_LAST, 100);
  const std::string& ns = c.name_space;
  auto writer = [&](const dds_topic_descriptor_t* desc, std::string_view name, dds_qos_t* q) {
    const std::string topic = dds_topic(ns, name);
    const dds_entity_t t = check(dds_create_topic(dds_->participant, desc, topic.c_str(), nullptr,
                                                  nullptr),
                                 "ros2: dds_create_topic");
    return check(dds_create_writer(dds_->participant, t, q, nullptr), "ros2: dds_create_writer");
  };
  auto reader = [&](const dds_topic_descriptor_t* desc, std::string_view name, dds_qos_t* q) {
    const std::string topic = dds_topic(ns, name);
    const dds_entity_t t = check(dds_create_topic(dds_->participant, desc, topic.c_str(), nullptr,
                                                  nullptr),
                                 "ros2: dds_create_topic");
    return check(dds_create_reader(dds_->participant, t, q, nullptr), "ros2: dds_create_reader");
  };
  try {
    dds_->scan = writer(&sensor_msgs_msg_dds__LaserScan__desc, kScanTopic, sensor);
    dds_->tf = writer(&tf2_msgs_msg_dds__TFMessage__desc, kTfTopic, tf);
    dds_->body = writer(&eyecontact_msgs_msg_dds__Body__desc, kBodyTopic, reliable);
    dds_->head = writer(&eyecontact_msgs_msg_dds__HeadPose__desc, kHeadTopic, reliable);
    dds_->situation = writer(&eyecontact_msgs_msg_dds__Situation__desc, kSituationTopic, reliable);
    dds_->state = writer(&eyecontact_msgs_msg_dds__State__desc, kStateTopic, reliable);
    dds_->action = writer(&eyecontact_msgs_msg_dds__Action__desc, kActionTopic, reliable);
    dds_->episode = writer(&eyecontact_msgs_msg_dds__Episode__desc, kEpisodeTopic, reliable);
    dds_->override_in = reader(&eyecontact_msgs_msg_dds__Override__desc, kOverrideTopic, reliable);
    // Best effort matches a face tracker's publisher of either reliability.
    if (options_.heads_in)
      dds_->pose_in = reader(&geometry_msgs_msg_dds__PoseStamped__desc, kHeadPoseInTopic, sensor);
  } catch (...) {
    dds_delete_qos(reliable);
    dds_delete_qos(sensor);
    dds_delete_qos(tf);
    throw;
  }
  dds_delete_qos(reliable);
  dds_delete_qos(sensor);
  dds_delete_qos(tf);
  scan_msg_.ranges.reserve(LaserScan::kMaxSteps);
  scan_log_ = logging::get("ros2");
}

Bridge::~Bridge() { stop(); }

void Bridge::start() {
  // The link's sides are claimed by the threads that use them first (no one has yet).
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "ros2-bridge");
    run();
  });
}

void Bridge::stop() {
  stop_.store(true);
  link_.bell.ring();
  if (thread_.joinable()) thread_.join();
}

Bridge::Stats Bridge::stats() const {
  return Stats{scans_.load(), tf_.load(), records_.load(), overrides_.load(), heads_in_.load(),
               rejected_in_.load()};
}

void Bridge::run() {
  const auto log = logging::get("ros2");
  std::uint64_t failures = 0;
  while (!stop_.load(std::memory_order_relaxed)) {
    link_.bell.wait(kWake);
    try {
      publish_scans();
      const Nanos now = clock_.now();
      publish_records(now);
      if (now - last_tf_ >= options_.tf_interval) publish_tf(options_.stamps.of_session(now));
      take_inputs();
    } catch (const std::exception& e) {
      if (failures++ % 100 == 0) log->error("ros2 bridge: {} ({} failures)", e.what(), failures);
    }
  }
  // What is still queued goes out (the last records: the episode, the session's end).
  publish_scans();
  publish_records(clock_.now());
}

void Bridge::publish_scans() {
  while (link_.scans.try_pop(scan_)) {
    encode_scan(scan_, options_.scan, options_.stamps, scan_msg_);
    sensor_msgs_msg_dds__LaserScan_ m{};
    fill(m.header, scan_msg_.header);
    m.angle_min = scan_msg_.angle_min;
    m.angle_max = scan_msg_.angle_max;
    m.angle_increment = scan_msg_.angle_increment;
    m.time_increment = scan_msg_.time_increment;
    m.scan_time = scan_msg_.scan_time;
    m.range_min = scan_msg_.range_min;
    m.range_max = scan_msg_.range_max;
    m.ranges._buffer = scan_msg_.ranges.data();
    m.ranges._length = m.ranges._maximum = static_cast<std::uint32_t>(scan_msg_.ranges.size());
    m.ranges._release = false;
    m.intensities = {0, 0, nullptr, false};
    if (dds_write(dds_->scan, &m) >= 0) scans_.fetch_add(1, std::memory_order_relaxed);
    // For the latency measurement (tools/measure-ros2): the scan by its header stamp, when its
    // bytes arrived and when it was written, both on the session clock.
    if (scan_log_->should_log(spdlog::level::debug))
      scan_log_->debug("scan stamp_ns {} received_ns {} written_ns {}",
                       from_time(scan_msg_.header.stamp).count(), scan_.received.count(),
                       clock_.now().count());
  }
}

void Bridge::publish_tf(const Time& stamp) {
  const std::vector<TransformStamped> v =
      frames_tf(options_.frames, options_.camera_pitch_rad, pan_rad_, tilt_rad_, stamp);
  std::vector<geometry_msgs_msg_dds__TransformStamped_> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    fill(out[i].header, v[i].header);
    out[i].child_frame_id = c_str(v[i].child_frame_id);
    out[i].transform.translation = {v[i].translation.x, v[i].translation.y, v[i].translation.z};
    out[i].transform.rotation = {v[i].rotation.x, v[i].rotation.y, v[i].rotation.z,
                                 v[i].rotation.w};
  }
  tf2_msgs_msg_dds__TFMessage_ m{};
  m.transforms._buffer = out.data();
  m.transforms._length = m.transforms._maximum = static_cast<std::uint32_t>(out.size());
  m.transforms._release = false;
  if (dds_write(dds_->tf, &m) >= 0) tf_.fetch_add(1, std::memory_order_relaxed);
  last_tf_ = options_.stamps.session_of(stamp);
}

void Bridge::publish_records(Nanos now) {
  (void)now;
  while (link_.records.try_pop(record_)) {
    std::string_view line = record_.line();
    const RecordMessage msg = encode_record(line, options_.stamps, options_.frames.laser_height_m);
    bool written = false;
    if (const auto* b = std::get_if<BodyMsg>(&msg)) {
      eyecontact_msgs_msg_dds__Body_ m{};
      fill(m.header, b->header);
      m.id = b->id;
      fill(m.pose, b->pose);
      m.theta_rad = b->theta_rad;
      m.distance_m = b->distance_m;
      m.confidence = b->confidence;
      m.target = b->target;
      written = dds_write(dds_->body, &m) >= 0;
    } else if (const auto* h = std::get_if<HeadPoseMsg>(&msg)) {
      eyecontact_msgs_msg_dds__HeadPose_ m{};
      fill(m.header, h->header);
      m.visible = h->visible;
      fill(m.pose, h->pose);
      m.yaw_rad = h->yaw_rad;
      m.pitch_rad = h->pitch_rad;
      m.roll_rad = h->roll_rad;
      m.confidence = h->confidence;
      written = dds_write(dds_->head, &m) >= 0;
    } else if (const auto* s = std::get_if<SituationMsg>(&msg)) {
      eyecontact_msgs_msg_dds__Situation_ m{};
      fill(m.header, s->header);
      m.situation = c_str(s->situation);
      m.alpha_rad = s->alpha_rad;
      m.beta_rad = s->beta_rad;
      m.theta_rad = s->theta_rad;
      written = dds_write(dds_->situation, &m) >= 0;
    } else if (const auto* st = std::get_if<StateMsg>(&msg)) {
      eyecontact_msgs_msg_dds__State_ m{};
      fill(m.header, st->header);
      m.from_state = c_str(st->from_state);
      m.to_state = c_str(st->to_state);
      written = dds_write(dds_->state, &m) >= 0;
    } else if (const auto* a = std::get_if<ActionMsg>(&msg)) {
      eyecontact_msgs_msg_dds__Action_ m{};
      fill(m.header, a->header);
      m.seq = a->seq;
      m.action = c_str(a->action);
      m.phase = c_str(a->phase);
      written = dds_write(dds_->action, &m) >= 0;
    } else if (const auto* e = std::get_if<EpisodeMsg>(&msg)) {
      eyecontact_msgs_msg_dds__Episode_ m{};
      fill(m.header, e->header);
      m.outcome = c_str(e->outcome);
      m.method = c_str(e->method);
      m.situation = c_str(e->situation);
      std::vector<char*> actions;
      for (const std::string& x : e->actions) actions.push_back(c_str(x));
      m.actions._buffer = actions.data();
      m.actions._length = m.actions._maximum = static_cast<std::uint32_t>(actions.size());
      m.actions._release = false;
      m.response_action = c_str(e->response_action);
      m.response_latency_s = e->response_latency_s;
      m.gaze_time_s = e->gaze_time_s;
      m.gaze_censored = e->gaze_censored;
      written = dds_write(dds_->episode, &m) >= 0;
    } else if (const auto* p = std::get_if<PtuPosition>(&msg)) {
      pan_rad_ = p->pan_rad;
      tilt_rad_ = p->tilt_rad;
      publish_tf(options_.stamps.of_record_t(p->t_s));
    }
    if (written) records_.fetch_add(1, std::memory_order_relaxed);
  }
}

void Bridge::take_inputs() {
  constexpr std::size_t kBatch = 8;
  void* samples[kBatch] = {};
  dds_sample_info_t infos[kBatch];
  dds_return_t n = dds_take(dds_->override_in, samples, infos, kBatch, kBatch);
  for (dds_return_t i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    const auto* o = static_cast<const eyecontact_msgs_msg_dds__Override_*>(samples[i]);
    const auto op = parse_override(o->action != nullptr ? o->action : "");
    if (op && options_.on_override) {
      options_.on_override(*op);
      overrides_.fetch_add(1, std::memory_order_relaxed);
    } else {
      rejected_in_.fetch_add(1, std::memory_order_relaxed);
      logging::get("ros2")->warn("ros2: override '{}' ignored (allowed: next, abort)",
                                 o->action != nullptr ? o->action : "");
    }
  }
  if (n > 0) dds_return_loan(dds_->override_in, samples, n);
  if (dds_->pose_in <= 0) return;
  void* poses[kBatch] = {};
  n = dds_take(dds_->pose_in, poses, infos, kBatch, kBatch);
  for (dds_return_t i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    const auto* p = static_cast<const geometry_msgs_msg_dds__PoseStamped_*>(poses[i]);
    PoseStampedMsg m;
    m.header.stamp = Time{p->header.stamp.sec, p->header.stamp.nanosec};
    m.header.frame_id = p->header.frame_id != nullptr ? p->header.frame_id : "";
    m.pose.position = {p->pose.position.x, p->pose.position.y, p->pose.position.z};
    m.pose.orientation = {p->pose.orientation.x, p->pose.orientation.y, p->pose.orientation.z,
                          p->pose.orientation.w};
    std::string why;
    if (const auto h = head_from_pose(m, options_.stamps, &why)) {
      link_.heads.publish(*h);
      link_.heads_bell.ring();
      heads_in_.fetch_add(1, std::memory_order_relaxed);
    } else {
      if (rejected_in_.fetch_add(1, std::memory_order_relaxed) % 100 == 0)
        logging::get("ros2")->warn("ros2: head pose ignored: {}", why);
    }
  }
  if (n > 0) dds_return_loan(dds_->pose_in, poses, n);
}

bool Ros2HeadSource::read(HeadObservation& out, std::chrono::milliseconds timeout) {
  if (inner_ != nullptr) (void)inner_->read(scratch_, timeout);  // the world steps on
  else link_.heads_bell.wait(timeout);
  return link_.heads.take(out);
}

}  // namespace eyecontact::ros2
