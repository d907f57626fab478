// A ROS 2 graph's other side, built on eProsima Fast DDS (the other rmw vendor) with types that
// fastddsgen generates from the same IDL (ros2/idl/): it subscribes to what eyecontactd's bridge
// (Cyclone DDS) publishes, writes one JSON line per sample with the time it arrived, and can
// publish an operator override and head poses. The cross-vendor test (test_ros2_interop.cpp)
// runs it beside a real-time --sim session and checks its lines against events.jsonl.
//
//   fastdds_peer --out FILE --seconds S [--domain D] [--namespace /NS]
//                [--override-on-state TO_STATE:next|abort] [--head-poses X,Y,Z,YAW_DEG]
//
// Discovery: unicast on 127.0.0.1 (UDPv4 only), participant id 5; the daemon's Cyclone DDS
// participants take indexes 0 … 4 (ports 7410 + 250·D + 2·i), which the initial peers name.
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <nlohmann/json.hpp>

#include "eyecontact_msgs/msg/ActionPubSubTypes.h"
#include "eyecontact_msgs/msg/BodyPubSubTypes.h"
#include "eyecontact_msgs/msg/EpisodePubSubTypes.h"
#include "eyecontact_msgs/msg/HeadPosePubSubTypes.h"
#include "eyecontact_msgs/msg/OverridePubSubTypes.h"
#include "eyecontact_msgs/msg/SituationPubSubTypes.h"
#include "eyecontact_msgs/msg/StatePubSubTypes.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "sensor_msgs/msg/LaserScanPubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"

using namespace eprosima::fastdds::dds;
using json = nlohmann::json;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop(int) { g_stop.store(true); }

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

template <class T>
std::int64_t stamp_ns(const T& header) {
  return static_cast<std::int64_t>(header.stamp().sec()) * 1'000'000'000LL +
         header.stamp().nanosec();
}

// NaN is not JSON: null.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

class Output {
 public:
  explicit Output(const std::string& path) : out_(path) {}
  void line(json j) {
    j["recv_ns"] = wall_ns();
    // CLOCK_MONOTONIC: the daemon's session clock in real time, for the scans' latency.
    j["recv_mono_ns"] = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::steady_clock::now().time_since_epoch())
                            .count();
    std::lock_guard<std::mutex> lock(mutex_);
    out_ << j.dump() << "\n";
    out_.flush();
  }

 private:
  std::mutex mutex_;
  std::ofstream out_;
};

struct Options {
  std::string out;
  double seconds = 20;
  int domain = 0;
  std::string ns = "/";
  std::string override_state, override_action;
  bool head_poses = false;
  double hx = 0, hy = 0, hz = 0, hyaw_deg = 0;
};

std::string topic(const Options& o, const std::string& name) {
  return "rt" + (o.ns == "/" ? std::string() : o.ns) + "/" + name;
}

template <class T, class F>
class Listener : public DataReaderListener {
 public:
  explicit Listener(F f) : f_(std::move(f)) {}
  void on_data_available(DataReader* reader) override {
    T sample;
    SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) f_(sample);
  }

 private:
  F f_;
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::signal(SIGTERM, on_stop);
  std::signal(SIGINT, on_stop);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--out") o.out = next();
    else if (a == "--seconds") o.seconds = std::stod(next());
    else if (a == "--domain") o.domain = std::stoi(next());
    else if (a == "--namespace") o.ns = next();
    else if (a == "--override-on-state") {
      const std::string v = next();
      const auto colon = v.find(':');
      o.override_state = v.substr(0, colon);
      o.override_action = colon == std::string::npos ? "next" : v.substr(colon + 1);
    } else if (a == "--head-poses") {
      o.head_poses = true;
      if (std::sscanf(next().c_str(), "%lf,%lf,%lf,%lf", &o.hx, &o.hy, &o.hz, &o.hyaw_deg) != 4) {
        std::cerr << "fastdds_peer: --head-poses X,Y,Z,YAW_DEG\n";
        return 2;
      }
    } else {
      std::cerr << "fastdds_peer: unknown argument " << a << "\n";
      return 2;
    }
  }
  if (o.out.empty()) {
    std::cerr << "fastdds_peer: --out FILE is needed\n";
    return 2;
  }
  Output out(o.out);

  DomainParticipantQos pq;
  pq.name("fastdds_peer");
  pq.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  pq.transport().user_transports.push_back(udp);
  pq.wire_protocol().participant_id = 5;
  for (int index = 0; index < 5; ++index) {
    eprosima::fastrtps::rtps::Locator_t peer;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
    peer.port = static_cast<std::uint32_t>(7400 + 250 * o.domain + 10 + 2 * index);
    pq.wire_protocol().builtin.initialPeersList.push_back(peer);
  }
  // Unicast only, on loopback: no multicast locators of its own.
  pq.wire_protocol().builtin.metatrafficMulticastLocatorList.clear();
  eprosima::fastrtps::rtps::Locator_t meta;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(meta, 127, 0, 0, 1);
  meta.port = static_cast<std::uint32_t>(7400 + 250 * o.domain + 10 + 2 * 5);
  pq.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(meta);
  DomainParticipant* p =
      DomainParticipantFactory::get_instance()->create_participant(o.domain, pq);
  if (p == nullptr) {
    std::cerr << "fastdds_peer: cannot create the participant\n";
    return 1;
  }
  Subscriber* sub = p->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  Publisher* pub = p->create_publisher(PUBLISHER_QOS_DEFAULT);

  // ROS 2's QoS: default (reliable, volatile, keep last 10); sensor data (best effort, keep last 5).
  DataReaderQos reliable = DATAREADER_QOS_DEFAULT;
  reliable.reliability().kind = RELIABLE_RELIABILITY_QOS;
  reliable.durability().kind = VOLATILE_DURABILITY_QOS;
  reliable.history().kind = KEEP_LAST_HISTORY_QOS;
  reliable.history().depth = 10;
  DataReaderQos sensor = reliable;
  sensor.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
  sensor.history().depth = 5;
  DataReaderQos tfq = reliable;
  tfq.history().depth = 100;

  std::vector<std::unique_ptr<DataReaderListener>> listeners;
  auto subscribe = [&](TopicDataType* type, const std::string& name, const DataReaderQos& q,
                       auto listener) {
    TypeSupport ts(type);
    ts.register_type(p);
    Topic* t = p->create_topic(topic(o, name), ts.get_type_name(), TOPIC_QOS_DEFAULT);
    listeners.push_back(std::move(listener));
    sub->create_datareader(t, q, listeners.back().get());
  };
  using namespace sensor_msgs::msg::dds_;
  using namespace tf2_msgs::msg::dds_;
  namespace em = eyecontact_msgs::msg::dds_;

  subscribe(new LaserScan_PubSubType(), "scan", sensor,
            std::make_unique<Listener<LaserScan_, std::function<void(const LaserScan_&)>>>(
                [&](const LaserScan_& m) {
                  std::size_t finite = 0;
                  for (float r : m.ranges()) finite += std::isfinite(r) ? 1 : 0;
                  out.line({{"topic", "scan"}, {"stamp_ns", stamp_ns(m.header())},
                            {"frame_id", m.header().frame_id()}, {"angle_min", m.angle_min()},
                            {"angle_max", m.angle_max()}, {"angle_increment", m.angle_increment()},
                            {"range_min", m.range_min()}, {"range_max", m.range_max()},
                            {"ranges", m.ranges().size()}, {"finite", finite}});
                }));
  subscribe(new TFMessage_PubSubType(), "tf", tfq,
            std::make_unique<Listener<TFMessage_, std::function<void(const TFMessage_&)>>>(
                [&](const TFMessage_& m) {
                  json frames = json::array();
                  std::int64_t stamp = 0;
                  for (const auto& t : m.transforms()) {
                    stamp = stamp_ns(t.header());
                    const auto& q = t.transform().rotation();
                    frames.push_back({{"parent", t.header().frame_id()},
                                      {"child", t.child_frame_id()},
                                      {"x", t.transform().translation().x()},
                                      {"y", t.transform().translation().y()},
                                      {"z", t.transform().translation().z()},
                                      {"qx", q.x()}, {"qy", q.y()}, {"qz", q.z()}, {"qw", q.w()}});
                  }
                  out.line({{"topic", "tf"}, {"stamp_ns", stamp}, {"transforms", frames}});
                }));
  subscribe(new em::Body_PubSubType(), "eyecontact/body", reliable,
            std::make_unique<Listener<em::Body_, std::function<void(const em::Body_&)>>>(
                [&](const em::Body_& m) {
                  out.line({{"topic", "body"}, {"stamp_ns", stamp_ns(m.header())},
                            {"frame_id", m.header().frame_id()}, {"id", m.id()},
                            {"x", m.pose().position().x()}, {"y", m.pose().position().y()},
                            {"theta_rad", num(m.theta_rad())}, {"distance_m", num(m.distance_m())},
                            {"confidence", num(m.confidence())}, {"target", m.target()}});
                }));
  subscribe(new em::HeadPose_PubSubType(), "eyecontact/head", reliable,
            std::make_unique<Listener<em::HeadPose_, std::function<void(const em::HeadPose_&)>>>(
                [&](const em::HeadPose_& m) {
                  out.line({{"topic", "head"}, {"stamp_ns", stamp_ns(m.header())},
                            {"visible", m.visible()}, {"x", num(m.pose().position().x())},
                            {"y", num(m.pose().position().y())},
                            {"z", num(m.pose().position().z())}, {"yaw_rad", num(m.yaw_rad())},
                            {"confidence", num(m.confidence())}});
                }));
  subscribe(new em::Situation_PubSubType(), "eyecontact/situation", reliable,
            std::make_unique<Listener<em::Situation_, std::function<void(const em::Situation_&)>>>(
                [&](const em::Situation_& m) {
                  out.line({{"topic", "situation"}, {"stamp_ns", stamp_ns(m.header())},
                            {"situation", m.situation()}, {"alpha_rad", num(m.alpha_rad())},
                            {"beta_rad", num(m.beta_rad())}, {"theta_rad", num(m.theta_rad())}});
                }));
  // The override goes out once, when the state machine reaches the named state.
  TypeSupport override_type(new em::Override_PubSubType());
  override_type.register_type(p);
  DataWriterQos wq = DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = RELIABLE_RELIABILITY_QOS;
  wq.durability().kind = VOLATILE_DURABILITY_QOS;
  wq.history().kind = KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 10;
  DataWriter* override_writer = pub->create_datawriter(
      p->create_topic(topic(o, "eyecontact/override"), override_type.get_type_name(),
                      TOPIC_QOS_DEFAULT),
      wq);
  std::atomic<bool> overridden{false};
  subscribe(new em::State_PubSubType(), "eyecontact/state", reliable,
            std::make_unique<Listener<em::State_, std::function<void(const em::State_&)>>>(
                [&](const em::State_& m) {
                  out.line({{"topic", "state"}, {"stamp_ns", stamp_ns(m.header())},
                            {"from", m.from_state()}, {"to", m.to_state()}});
                  if (!o.override_state.empty() && m.to_state() == o.override_state &&
                      !overridden.exchange(true)) {
                    em::Override_ ov;
                    ov.action(o.override_action);
                    override_writer->write(&ov);
                    out.line({{"topic", "override_sent"}, {"action", o.override_action},
                              {"stamp_ns", wall_ns()}});
                  }
                }));
  subscribe(new em::Action_PubSubType(), "eyecontact/action", reliable,
            std::make_unique<Listener<em::Action_, std::function<void(const em::Action_&)>>>(
                [&](const em::Action_& m) {
                  out.line({{"topic", "action"}, {"stamp_ns", stamp_ns(m.header())},
                            {"seq", m.seq()}, {"action", m.action()}, {"phase", m.phase()}});
                }));
  subscribe(new em::Episode_PubSubType(), "eyecontact/episode", reliable,
            std::make_unique<Listener<em::Episode_, std::function<void(const em::Episode_&)>>>(
                [&](const em::Episode_& m) {
                  out.line({{"topic", "episode"}, {"stamp_ns", stamp_ns(m.header())},
                            {"outcome", m.outcome()}, {"method", m.method()},
                            {"situation", m.situation()}, {"actions", m.actions()}});
                }));

  // Head poses, as a ROS 2 face tracker publishes them (geometry_msgs/PoseStamped, 30 Hz).
  std::atomic<bool> stop{false};
  std::thread poses;
  if (o.head_poses) {
    TypeSupport pose_type(new geometry_msgs::msg::dds_::PoseStamped_PubSubType());
    pose_type.register_type(p);
    DataWriter* w = pub->create_datawriter(
        p->create_topic(topic(o, "eyecontact/head_pose_in"), pose_type.get_type_name(),
                        TOPIC_QOS_DEFAULT),
        wq);
    poses = std::thread([&, w] {
      std::uint64_t sent = 0;
      while (!stop.load()) {
        geometry_msgs::msg::dds_::PoseStamped_ m;
        const std::int64_t now = wall_ns();
        m.header().stamp().sec(static_cast<std::int32_t>(now / 1'000'000'000LL));
        m.header().stamp().nanosec(static_cast<std::uint32_t>(now % 1'000'000'000LL));
        m.header().frame_id("room");
        m.pose().position().x(o.hx);
        m.pose().position().y(o.hy);
        m.pose().position().z(o.hz);
        const double yaw = o.hyaw_deg * M_PI / 180.0;
        m.pose().orientation().z(std::sin(yaw / 2));
        m.pose().orientation().w(std::cos(yaw / 2));
        if (w->write(&m)) ++sent;
        std::this_thread::sleep_for(std::chrono::milliseconds(33));
      }
      out.line({{"topic", "head_poses_sent"}, {"count", sent}, {"stamp_ns", wall_ns()}});
    });
  }

  // Until --seconds have passed or SIGTERM/SIGINT.
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.seconds);
  while (!g_stop.load() && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  stop.store(true);
  if (poses.joinable()) poses.join();
  p->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(p);
  return 0;
}
