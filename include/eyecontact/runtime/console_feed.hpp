#pragma once
// The live session's side of the operator console (docs/console.md). The loop fills a
// ConsoleSnapshot each tick (fill_console_snapshot: copies of fixed-size values, no heap, no
// lock) and publishes it through a LatestBox; the record writer offers each record it has written
// to a bounded SPSC queue; the laser-capture thread publishes its newest scan through another
// LatestBox (Channels::scans_to_console). LiveConsoleFeed, on the console thread, takes the
// newest of each and makes the JSON the server sends. Nothing of the console can slow the
// loop: a console that stops taking only lets the boxes overwrite and the queue drop.

#include <memory>
#include <string>

#include "eyecontact/console/server.hpp"
#include "eyecontact/console/snapshot.hpp"
#include "eyecontact/core/latest_box.hpp"
#include "eyecontact/core/record.hpp"
#include "eyecontact/core/spsc_queue.hpp"
#include "eyecontact/output/eye_animator.hpp"
#include "eyecontact/output/eye_renderer.hpp"
#include "eyecontact/runtime/session.hpp"
#include "eyecontact/runtime/tick_loop.hpp"
#include "eyecontact/tracking/scan_points.hpp"  // LaserGeometry

namespace eyecontact {

struct ConsoleLink {
  static constexpr std::size_t kRecordQueue = 512;  // ≈ 5 s of a session's records, 1 MiB
  ConsoleLink() : records(kRecordQueue) {}
  LatestBox<console::ConsoleSnapshot> snapshots;  // loop -> console
  SpscQueue<Record> records;                      // record writer -> console
  LatestBox<output::EyeCommand> eyes;             // loop (behaviour shell) -> console
};

// The eye display's image as the console sends it: the eye display's renderer and animator run
// on the console thread from the same commands, at a small size, grey:
// [u16 width, u16 height, u8 channels = 1, 3 bytes 0] (little-endian) + width × height bytes.
class ConsoleEyes {
 public:
  ConsoleEyes(const output::EyeRendererParams& renderer, const output::BlinkParams& blink);
  // Takes the newest command (if any) and renders the eyes at `now` (session clock) into
  // `message`; false when there has never been a command.
  bool render(LatestBox<output::EyeCommand>& box, Nanos now, std::string& message);

 private:
  output::EyeRenderer renderer_;
  output::EyeAnimator animator_;
  output::EyeCommand command_;
  bool have_ = false;
  cv::Mat frame_;
};

// The loop's state at `now` into `s` (the tick: no allocation). `p99_ms`: the period's 99th
// percentile, which the caller refreshes now and then (it walks the histogram).
void fill_console_snapshot(console::ConsoleSnapshot& s, const Session& session,
                           const LoopStats& loop, double p99_ms, std::uint64_t records_lost,
                           Nanos now);


class LiveConsoleFeed final : public console::ConsoleFeed {
 public:
  // `eyes`: the eye display's look (null: the session has no eye display).
  LiveConsoleFeed(ConsoleLink& link, LatestBox<LaserScan>* scans, const LaserGeometry& geometry,
                  std::string scene, std::unique_ptr<ConsoleEyes> eyes = nullptr);
  bool poll(Nanos now, std::string& snapshot, std::vector<std::string>& records) override;
  const std::string& scene() const override { return scene_; }
  bool request_override(console::OverrideAction action, std::string* why) override;
  bool eye_image(std::string& message) override;
  // The laser's box, once the pipeline exists (before the console thread starts).
  void scans(LatestBox<LaserScan>* box) { scans_ = box; }

 private:
  ConsoleLink& link_;
  LatestBox<LaserScan>* scans_;
  LaserGeometry geometry_;
  std::string scene_;
  console::ConsoleSnapshot snapshot_;
  console::ConsolePoints points_;
  std::unique_ptr<LaserScan> scan_ = std::make_unique<LaserScan>();
  Record record_;
  std::unique_ptr<ConsoleEyes> eyes_;
  Nanos now_{0};
};

}  // namespace eyecontact
