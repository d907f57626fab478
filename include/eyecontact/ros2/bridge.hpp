#pragma once
// The ROS 2 bridge's shell (docs/ros2.md): one thread and one Cyclone DDS participant. It takes
// what the session hands it through bounded lock-free hand-offs (Ros2Link), turns it into ROS 2
// messages (ros2/messages.hpp) and writes them; it takes operator overrides and head poses from
// ROS 2 subscriptions. Nothing of it can slow the 30 Hz loop: the loop and the other threads
// only push into the link's queues (a stalled bridge lets them drop, counted) and ring its
// doorbell. Built only with ros2.enabled; off, no DDS entity, thread or socket exists.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include <spdlog/logger.h>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/doorbell.hpp"
#include "eyecontact/core/latest_box.hpp"
#include "eyecontact/core/observations.hpp"
#include "eyecontact/core/record.hpp"
#include "eyecontact/core/spsc_queue.hpp"
#include "eyecontact/ros2/messages.hpp"
#include "eyecontact/vision/head_source.hpp"

namespace eyecontact::ros2 {

// The hand-offs between the session and the bridge.
struct Ros2Link {
  static constexpr std::size_t kScanQueue = 8;      // ≈ 0.8 s of scans, 13 KiB
  static constexpr std::size_t kRecordQueue = 512;  // ≈ 5 s of a session's records, 1 MiB
  Ros2Link() : scans(kScanQueue), records(kRecordQueue) {}
  SpscQueue<LaserScan> scans;        // laser-capture -> bridge: every scan
  SpscQueue<Record> records;         // record writer -> bridge: every record as written
  Doorbell bell;                     // rung by laser-capture with each scan
  LatestBox<HeadObservation> heads;  // bridge -> camera-capture (vision.source: ros2)
  Doorbell heads_bell;               // rung by the bridge with each head pose
};

// Cyclone DDS's configuration for ros2.* (XML): the interface, unicast peers or multicast
// discovery, participant indexes picked from 0 up (fixed ports: docs/ros2.md, "Network").
std::string cyclone_config(const Ros2Config& config);

struct BridgeOptions {
  Ros2Config config;
  FramesConfig frames;
  double camera_pitch_rad = 0.0;
  ScanGeometry scan;
  StampMap stamps;
  // Operator overrides from /eyecontact/override (the bridge's thread calls it).
  std::function<void(OperatorOverride)> on_override;
  bool heads_in = false;  // vision.source: ros2: subscribe to the head poses
  std::chrono::milliseconds tf_interval{100};  // /tf at least this often
};

class Bridge {
 public:
  struct Stats {
    std::uint64_t scans = 0, tf = 0, records = 0, overrides = 0, heads_in = 0, rejected_in = 0;
  };
  // Creates the DDS domain, participant, topics, writers and readers; throws std::runtime_error
  // naming the DDS call and its error when Cyclone DDS refuses (a bad interface, no free port).
  Bridge(BridgeOptions options, Ros2Link& link, const Clock& session_clock);
  ~Bridge();
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;
  void start();  // the bridge's thread ("ros2-bridge")
  void stop();   // joins; idempotent; the DDS entities are deleted by the destructor
  Stats stats() const;

 private:
  struct Dds;
  void run();
  void publish_scans();
  void publish_records(Nanos now);
  void publish_tf(const Time& stamp);
  void take_inputs();

  BridgeOptions options_;
  Ros2Link& link_;
  const Clock& clock_;
  std::unique_ptr<Dds> dds_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> scans_{0}, tf_{0}, records_{0}, overrides_{0}, heads_in_{0},
      rejected_in_{0};
  // The bridge thread's scratch (reused: no allocation per scan once warm).
  LaserScan scan_;
  LaserScanMsg scan_msg_;
  Record record_;
  double pan_rad_ = 0.0, tilt_rad_ = 0.0;
  Nanos last_tf_{0};
  std::shared_ptr<spdlog::logger> scan_log_;
};

// vision.source: ros2: the head poses the bridge took from ROS 2, as the camera-capture thread's
// head input. `inner` (a simulated lab's world, stepped by the same thread) is read and its
// observations are dropped, so the virtual participant still lives while ROS 2 says where the
// head is; null on the robot.
class Ros2HeadSource final : public HeadSource {
 public:
  Ros2HeadSource(Ros2Link& link, HeadSource* inner) : link_(link), inner_(inner) {}
  bool read(HeadObservation& out, std::chrono::milliseconds timeout) override;

 private:
  Ros2Link& link_;
  HeadSource* inner_;
  HeadObservation scratch_;
};

}  // namespace eyecontact::ros2
