#pragma once
// UrgDriver: the host side of a Hokuyo URG-04LX over any serial::Link (a serial port, a pty of
// the emulator, or TCP). Implements LaserSource for the laser-capture thread.
//
// Threading: one thread calls connect()/read()/close() (the laser-capture thread); stats(),
// connected() and the identity getters may be called from any thread (they return copies).
//
// What it does (docs/protocols.md A3, A9): QT mode probe (SCIP 1.1 → "SCIP2.0", TM adjust mode →
// "TM2", still streaming → QT and read up to 3 blocks, silence → next bit rate), PP/VV/II, an
// optional TM0/TM1×n/TM2 clock calibration, then an MD stream. Device trouble is a value: bad
// sums and garbage are counted and the scan dropped; unplug, EIO, ENOENT and silence lead to a
// reconnect with exponential backoff (Part C #1, #5, #6, #8, #10), and so does a port that another
// process owns (Link::busy()). It never throws for the device.

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/devices/device_health.hpp"
#include "eyecontact/devices/laser_source.hpp"
#include "eyecontact/devices/scip/reply_parser.hpp"
#include "eyecontact/devices/scip/request.hpp"
#include "eyecontact/devices/scip/urg04lx.hpp"
#include "eyecontact/devices/serial/link.hpp"

namespace eyecontact::scip {

// Maps the sensor's 24-bit millisecond timer to the host clock (A7, Part C #7). Pure: the caller
// passes both times. The offset estimate is the minimum of (host receive − sensor time −
// scan_end_delay) over a window: every sample is the true offset plus a non-negative transport
// latency, so the minimum bounds it from above and converges on the least-delayed block. A sample
// that moves the offset by more than `max_jump` is rejected; `jumps_to_recalibrate` such samples
// in a row mean the sensor clock really changed (reset, reboot) and the mapping starts over.
class SensorClockMapper {
 public:
  struct Config {
    std::size_t window = 64;              // samples (≈ 6.4 s of 10 Hz scans)
    Nanos max_jump = std::chrono::seconds(1);  // Part C #7: sanity bound on offset changes
    int jumps_to_recalibrate = 3;
  };
  struct Result {
    Nanos stamp{0};
    bool rejected = false;      // this sample was an outlier (stamp from the old offset)
    bool recalibrated = false;  // the mapping started over with this sample
    bool wrapped = false;       // the 24-bit timer wrapped since the last sample
  };
  SensorClockMapper() : SensorClockMapper(Config{}) {}
  explicit SensorClockMapper(Config config) : config_(config) {}

  // `sensor_ms` raw 24-bit timer of an event that the host saw complete at `host_receive`, at the
  // earliest `scan_end_delay` after the event (the rest of the revolution, A7).
  Result map(std::uint32_t sensor_ms, Nanos host_receive, Nanos scan_end_delay);
  void reset();

  std::optional<Nanos> offset() const { return offset_; }
  // The sensor timer without wrap-around (ms since the mapping started, plus the first value).
  std::int64_t unwrapped_ms() const { return unwrapped_ms_; }
  std::uint64_t wraps() const { return wraps_; }

 private:
  Config config_;
  std::optional<Nanos> offset_;
  std::vector<Nanos> window_;  // ring of recent samples
  std::size_t next_ = 0;
  bool have_last_ = false;
  std::uint32_t last_raw_ = 0;
  std::int64_t unwrapped_ms_ = 0;
  std::uint64_t wraps_ = 0;
  int jump_run_ = 0;
};

struct UrgDriverConfig {
  // Bit rates tried in order when the sensor does not answer QT (A1: urg_c tries the requested
  // rate first, then 19200, 38400, 115200). Empty: only the link's own rate. No effect on USB/TCP.
  std::vector<unsigned> bit_rates{};
  // The MD request; start/end < 0 take AMIN/AMAX from PP. Default = MD0044072500000 (A5, A8).
  int start_step = -1;
  int end_step = -1;
  int cluster = 0;  // 00 behaves as 1 (A5)
  int scan_interval = 0;
  bool calibrate_clock = true;  // TM0, TM1 × tm_samples, TM2 (A9)
  int tm_samples = 5;
  // Start-up: the longest gap between bytes of one reply, and per command the longest wait
  // (a streaming sensor at 19200 bit/s needs ~3.3 s for 3 blocks before QT's reply, A1/A9).
  std::chrono::milliseconds reply_gap{400};
  std::chrono::milliseconds command_deadline{4000};
  // Silence: no scan for this long while streaming → reconnect (Part C #6, #8): ten periods.
  Nanos silence_timeout = 10 * kUrg04lxScanPeriod;
  // Reconnect backoff: first retry after backoff_initial, doubling to backoff_max; reset once a
  // connection delivers a scan, so a link that connects and dies at once cannot storm (Part C #4).
  Nanos backoff_initial = std::chrono::milliseconds(100);
  Nanos backoff_max = std::chrono::seconds(2);
  bool reconnect = true;
  SensorClockMapper::Config clock_mapping{};
  // Raw capture: every byte received, and "byte_offset host_time_ns" lines in <path>.times.
  std::string capture_path;
};

class UrgDriver final : public LaserSource {
 public:
  enum class State { kDisconnected, kConnecting, kStreaming };

  struct Stats {
    std::uint64_t scans = 0;           // delivered
    std::uint64_t connects = 0;        // successful start-ups
    std::uint64_t connect_failures = 0;
    std::uint64_t reconnects = 0;      // disconnects after which a reconnect was scheduled
    std::uint64_t link_closed = 0;     // EOF/hang-up (unplug)
    std::uint64_t link_errors = 0;     // EIO and other read/write errors
    std::uint64_t open_failures = 0;   // ENOENT and friends
    std::uint64_t busy = 0;            // opens refused: another process owns the port
    std::uint64_t silences = 0;        // no scan within silence_timeout
    // scans dropped, by the reason decode_scan gave (A7)
    std::uint64_t dropped_bad_sum = 0;
    std::uint64_t dropped_bad_status = 0;   // status not 99 (incl. hardware trouble 50..97)
    std::uint64_t dropped_malformed = 0;    // echo/timestamp/characters/length
    std::uint64_t unexpected_replies = 0;   // replies that are no scan block of our stream
    // parser-level garbage (ReplyParser::Stats, summed over connections)
    std::uint64_t bad_sum_lines = 0;
    std::uint64_t bad_status_lines = 0;
    std::uint64_t garbage_lines = 0;
    std::uint64_t overlong = 0;
    std::uint64_t discarded_bytes = 0;
    std::uint64_t sum_warnings = 0;         // VV/II sums (tolerated, A2 / Part C)
    std::uint64_t hardware_errors = 0;      // replies with 50..97 (A3)
    // clock mapping (Part C #7)
    std::uint64_t timer_wraps = 0;
    std::uint64_t clock_outliers = 0;
    std::uint64_t clock_recalibrations = 0;
    std::uint64_t bytes_received = 0;
    // host receive time − mapped stamp of the last scan: the revolution after step 0 plus the
    // transport (A7); what a consumer of the stamp "loses"
    std::int64_t last_receive_delay_us = 0;
    // window-minimum offset − TM offset: the fixed delay between the last step and the block's
    // arrival (sensor send time + transport floor); 0 without a usable TM calibration
    std::int64_t clock_bias_us = 0;
    // start-up facts
    std::uint64_t scip11_switches = 0;
    std::uint64_t tm_mode_exits = 0;
    std::uint64_t stream_stops = 0;  // sensor was still streaming at start-up
  };

  UrgDriver(std::unique_ptr<serial::Link> link, Clock& clock, UrgDriverConfig config = {});
  ~UrgDriver() override;  // close(): QT, link closed
  UrgDriver(const UrgDriver&) = delete;
  UrgDriver& operator=(const UrgDriver&) = delete;

  // One start-up attempt now (open, probe, PP/VV/II, TM, MD). False with last_error() set.
  bool connect();
  // LaserSource: waits up to `timeout` for the next scan, reconnecting as needed in between.
  bool read(LaserScan& out, std::chrono::milliseconds timeout) override;
  // QT (stops the stream and the laser, A5), reads through its reply, closes the link.
  void close();

  State state() const;
  bool connected() const { return state() == State::kStreaming; }
  Stats stats() const;
  std::string last_error() const;
  std::optional<VersionInfo> version() const;
  std::optional<SensorParams> params() const;
  std::optional<SensorState> sensor_state() const;
  // Host − sensor offset from the last TM calibration, and its round trip (A9).
  std::optional<Nanos> calibrated_offset() const;
  std::optional<Nanos> clock_offset() const;  // current mapping
  std::string describe() const { return link_->describe(); }
  // Host time when the current reconnect wait ends (for tests/diagnostics).
  Nanos next_attempt() const { return next_attempt_; }
  // Up from the first scan of a connection; down (unplugged, io_error, open_failed, busy, silent,
  // hardware_error) until the next; garbage = scans and lines dropped while streaming.
  const DeviceHealth& health() const { return health_; }

 private:
  bool start_up();
  bool probe_mode();
  bool command(const Request& r, std::string_view what);  // send + await its reply (status 00)
  bool send(const Request& r);
  enum class Await { kGot, kSilent, kNoMatch, kTooManyForeign, kLinkDown };
  Await await_reply(std::string_view echo, int max_foreign);
  serial::ReadStatus pump(std::chrono::milliseconds timeout);  // one link read into rx_
  bool next_reply();                              // one complete reply from rx_ into parser_
  bool handle_stream_reply(LaserScan& out);
  void disconnect(std::string_view why, bool count_reconnect, DeviceFault fault);
  std::uint64_t garbage_total() const;  // dropped scans + parser garbage, all connections
  void note_garbage();                  // reports new garbage to health_ while streaming
  void set_state(State s, std::string_view why);
  void set_error(std::string msg);
  void publish_stats();
  void capture(const char* data, std::size_t n, Nanos t);
  void open_capture();
  void close_capture();

  std::unique_ptr<serial::Link> link_;
  Clock& clock_;
  UrgDriverConfig config_;

  ReplyParser parser_;
  std::array<char, 4096> rx_{};
  std::size_t rx_begin_ = 0, rx_end_ = 0;
  Nanos rx_time_{0};  // host time the bytes in rx_ arrived

  State state_ = State::kDisconnected;
  Nanos next_attempt_{0};
  Nanos backoff_;
  bool backoff_armed_ = false;  // reset the backoff at the first scan of a connection
  Nanos last_scan_time_{0};
  std::string stream_echo_;
  ScanParams stream_params_{};
  Nanos scan_end_delay_{0};
  SensorClockMapper mapper_;
  std::uint32_t seq_ = 0;
  std::string last_logged_error_;
  std::optional<Nanos> tm_offset_;  // this connection's TM calibration
  std::uint32_t tm_raw_ms_ = 0;     // the sensor time TM's offset refers to (wrap check)
  int connection_scans_ = 0;
  int last_foreign_ = 0;  // replies await_reply() skipped before returning
  bool closed_ = false;  // close() was called: read() does not reconnect until connect()
  DeviceHealth health_;
  std::uint64_t garbage_noted_ = 0;
  std::uint64_t bad_status_at_last_scan_ = 0;  // status-only answers since: hardware trouble
  DeviceFault connect_fault_ = DeviceFault::kSilent;  // why the last start-up failed

  std::FILE* capture_ = nullptr;
  std::FILE* capture_times_ = nullptr;
  std::uint64_t capture_offset_ = 0;

  mutable std::mutex mutex_;  // guards the published copies below
  Stats stats_;               // owned by the driver thread
  Stats published_;
  State published_state_ = State::kDisconnected;
  std::string error_;
  std::optional<VersionInfo> version_;
  std::optional<SensorParams> params_;
  std::optional<SensorState> sensor_state_;
  std::optional<Nanos> calibrated_offset_;
  std::optional<Nanos> clock_offset_;
};

std::string_view to_string(UrgDriver::State s);

}  // namespace eyecontact::scip
