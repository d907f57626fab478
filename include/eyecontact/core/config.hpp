#pragma once
// The typed configuration of eyecontact. Every key lives in exactly one place: the describe()
// function in src/core/config.cpp, which both the YAML reader (with validation) and the writer
// (the effective config copied into each session folder) walk. Defaults are the member
// initialisers below; config/eyecontact.yaml and config/sim.yaml document every key.

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "eyecontact/core/geometry.hpp"

namespace eyecontact {

// Study conditions (paper §6.4): which attention-capture ladder a session runs.
enum class Condition { M1, M2, M3, M4 };
// Viewing situations of the target person relative to the robot (paper §4.2).
enum class Situation { CFOV, NPFOV, FPFOV, OFOV, UNKNOWN };

std::string_view to_string(Condition c);
std::string_view to_string(Situation s);
std::optional<Condition> parse_condition(std::string_view s);
std::optional<Situation> parse_situation(std::string_view s);

struct SessionConfig {
  Condition condition = Condition::M4;
  std::string participant = "P00";
  std::string log_dir = "sessions";
  double duration_s = 120.0;  // paper §6.3: sessions of about 120 s
  double observe_s = 60.0;    // paper §6.3: the robot only tracks for the first 60 s
};

struct LoopConfig {
  double rate_hz = 30.0;            // paper §4.2: 30 frames/s
  int realtime_priority = 0;        // SCHED_FIFO priority for the loop thread; 0 = do not ask
  bool lock_memory = false;         // mlockall(MCL_CURRENT | MCL_FUTURE)
  double overrun_warn_interval_s = 5.0;  // at most one overrun warning per interval
};

struct QueueConfig {
  int scans = 8;          // laser-capture -> particle-filter
  int bodies = 16;        // particle-filter -> srm
  int heads = 64;         // camera-capture -> srm
  int ptu_commands = 16;  // loop -> ptu-driver
};

struct RecordConfig {
  int queue_capacity = 4096;      // records buffered between producers and the writer thread
  double fsync_interval_s = 1.0;  // each record is write()n at once; fdatasync at most this often
};

struct LoggingConfig {
  std::string level = "info";  // spdlog levels, "info" or "info,laser=debug"
  bool to_file = true;         // operator.log in the session folder
};

// The operator console (docs/console.md): an HTTP + WebSocket server inside the daemon.
struct ConsoleConfig {
  std::string bind = "none";  // none (off), PORT (on 127.0.0.1) or ADDRESS:PORT (IPv4)
};

// The ROS 2 DDS bridge (docs/ros2.md): the session's scans, frames, bodies, head pose,
// situation, state machine and episodes as ROS 2 topics; overrides and head poses from ROS 2.
// Off: no DDS thread, socket or library is started.
struct Ros2Config {
  bool enabled = false;
  int domain_id = 0;                // ROS_DOMAIN_ID: UDP ports 7400 + 250 × domain_id + …
  std::string name_space = "/";     // key `namespace`: "/" → /scan; "/robot1" → /robot1/scan
  std::string interface = "auto";   // network interface (name or IPv4 address); auto: DDS's choice
  std::string peers = "none";       // unicast discovery peers (IPv4, comma-separated); none: multicast
};

// Poses of the devices in the room frame (core/geometry.hpp).
struct FramesConfig {
  Pose2 laser{0.0, 0.0, 0.0};
  double laser_height_m = 1.2;              // shoulder height of a seated adult
  Pose2 camera{0.1, 0.0, 0.0};              // person-facing camera on the laser's tripod
  double camera_height_m = 1.2;
  Pose2 robot_head{0.79, 1.13, kPi};        // pan axis of the moving robot head, rest heading
  double robot_head_height_m = 1.2;
  Pose2 forehead_camera{0.0, 0.0, 0.0};     // relative to the robot head's pan frame
};

// The serial devices. A port of "none" disables the device (its thread idles; nothing is faked).
struct DeviceConfig {
  std::string port;
  int baud = 0;
};
// The PTU's motion settings, set on the unit at each bring-up (PA/TA, PB/TB); 0 = keep the
// unit's own (docs/protocols.md B7: factory 2000 pos/s², 1000 pos/s).
struct PtuDeviceConfig : DeviceConfig {
  double accel_rad_s2 = 0.0;
  double base_speed_rad_s = 0.0;
};
struct DevicesConfig {
  DeviceConfig laser{"/dev/eyecontact-laser", 115200};  // URG-04LX; "tcp:HOST:PORT" for Ethernet
  PtuDeviceConfig ptu{{"/dev/eyecontact-ptu", 9600}};   // PTU-D46 factory rate (docs/protocols.md B1)
  bool capture = true;  // laser.scip and ptu.log in the session folder
};

// BTM (paper §4.2): the ellipse body model and the particle filter. The rest of the tracker's
// parameters keep their defaults (include/eyecontact/tracking/body_tracker_params.hpp).
struct BodyConfig {
  double tracking_distance_m = 3.0;     // paper Table 1
  double shoulder_semi_axis_m = 0.23;   // half shoulder width of an adult
  double depth_semi_axis_m = 0.12;      // half chest depth
  double sigma_d_m = 0.03;              // confidence α = exp(−d_max²/σ_d), σ_d = sigma_d_m²
  int particles = 600;                  // the most per person; KLD-sampling adapts below it
  int max_tracks = 2;                   // paper Table 1: two people
  int birth_scans = 3;
  int death_misses = 10;
  double max_turn_rate_rad_s = deg_to_rad(120.0);
};

// HDTM and FDM (paper §4.2, §4.3; issue 5): where head observations come from, the camera
// pipeline's models and thresholds, the UDP head input, the forehead camera's frontal-face
// detector. Model files: tools/fetch-models (npm) and tools/install-deps (Debian).
enum class HeadInput { kCamera, kUdp, kNone, kRos2 };
enum class FaceDetectorKind { kBlazeFace, kHaar, kLbp };
enum class LandmarkKind { kDlib68, kKeypoints };
enum class PoseSolverKind { kLearned, kPnp };
struct VisionCameraConfig {
  std::string device = "/dev/video0";  // V4L2 device, camera index, video file or image pattern
  int width_px = 640;
  int height_px = 480;
  double fps = 30.0;                       // paper §4.2: 30 frames/s
  double hfov_rad = deg_to_rad(60.0);      // used when fx_px is 0 (uncalibrated)
  double fx_px = 0.0, fy_px = 0.0;         // calibrated focal lengths; 0 = from hfov
  double cx_px = 0.0, cy_px = 0.0;         // principal point; 0 = image centre
  double pitch_rad = 0.0;                  // camera tilt, positive up (pose: frames.camera)
  double reconnect_interval_s = 1.0;
};
struct VisionModelsConfig {
  std::string blazeface = "models/blazeface/face_detection_front_128x128_barracuda.onnx";
  std::string blazeface_back = "models/blazeface/face_detection_back_256x256_barracuda.onnx";
  std::string dlib68 = "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";
  std::string haar = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_alt2.xml";
  std::string lbp = "/usr/share/opencv4/lbpcascades/lbpcascade_frontalface_improved.xml";
  std::string profile = "/usr/share/opencv4/haarcascades/haarcascade_profileface.xml";
  // Not a key: the folder of the config file these paths came from (set by load_config_file;
  // empty for embedded configs). Relative model paths are looked up there first
  // (vision::resolve_model_path).
  std::string config_dir;
};
struct VisionUdpConfig {
  std::string bind = "127.0.0.1";  // loopback: only local trackers may send
  int port = 5005;
  // The trackers that may send: IPv4 addresses or prefixes (A.B.C.D or A.B.C.D/N), separated by
  // commas. Datagrams from other sources are dropped, and `eyecontact service-network` lets the
  // service receive from these (IPAddressAllow=).
  std::string allow_from = "127.0.0.1";
};
struct FdmConfig {
  std::string device = "none";                   // forehead camera (as vision.camera.device)
  FaceDetectorKind detector = FaceDetectorKind::kBlazeFace;
  double hfov_rad = deg_to_rad(60.0);
  double max_yaw_rad = deg_to_rad(15.0);         // frontal: |yaw| to the line of sight
  double max_pitch_rad = deg_to_rad(15.0);
  int on_frames = 3;                             // debounce: frames before "looks at me"
  int off_frames = 3;                            // … and before it ends
};
struct VisionConfig {
  HeadInput source = HeadInput::kCamera;
  VisionCameraConfig camera;
  FaceDetectorKind detector = FaceDetectorKind::kBlazeFace;
  LandmarkKind landmarks = LandmarkKind::kDlib68;
  bool profile_fallback = true;                  // profile cascade when the face is lost
  bool mirror_landmarks = true;                  // dlib68: average with the mirrored face's fit
  // BlazeFace: when the front model finds no face in the whole frame, the back model (256×256,
  // made for smaller faces) looks at it, and a face it finds stands when the front model finds it
  // again in a view of five times its size (FaceAnalyzer::search).
  bool far_face_search = true;
  // The head pose from the 68 landmarks and the keypoints: solvePnP on the mean face, or the
  // learned correction of it (built in, vision/pose_regressor.hpp; trained on rendered heads of
  // one shape, so opt-in until it is shown to hold on people: docs/vision.md).
  PoseSolverKind pose = PoseSolverKind::kPnp;
  VisionModelsConfig models;
  double score_threshold = 0.75;                 // BlazeFace (MediaPipe's default)
  int min_face_px = 40;
  double roi_scale = 2.0;                        // tracking ROI, times the last face box
  int hold_frames = 3;                           // frames a lost head is held before "not visible"
  double wide_yaw_rad = deg_to_rad(45.0);        // beyond: the 68-point fit is coarse
  double filter_min_cutoff_hz = 1.5;             // One-Euro filter
  double filter_beta = 0.3;
  VisionUdpConfig udp;
  FdmConfig fdm;
};

// EBM (paper §4.3, Table 1): the CG eyes projected on the mask, and their blink.
struct EyesConfig {
  std::string display = ":0";      // X display of the projector ("none" = headless)
  int width_px = 640;              // frame size: the projector's resolution
  int height_px = 360;
  double fps = 30.0;               // render rate of the eye thread
  bool record_video = true;        // eyes.avi (MJPG) in the session folder
  bool mirror = false;             // mirror left-right (rear projection)
  double max_eye_turn_rad = deg_to_rad(90.0);  // paper Table 1: eye turn −90°…+90°
  double blink_rate_hz = 1.0;      // paper Table 1: 1 blink/s
  double blink_duration_s = 3.0;   // paper §6.4: awareness = blinking "about 3s"
};
// RT (paper §4.3): the reference term, spoken by espeak-ng.
struct SpeechConfig {
  std::string text = "excuse me";  // paper §4.3
  std::string voice = "en-us";     // espeak-ng voice name
  int rate_wpm = 150;              // speaking rate, words per minute
  bool playback = true;            // also play to the sound device (the WAV is always written)
  std::string device = "default";  // ALSA PCM for playback
};
struct OutputConfig {
  EyesConfig eyes;
  SpeechConfig speech;
};

// SRM (paper §4.2): the rule thresholds and the debounce.
struct SrmConfig {
  double cfov_alpha_max_rad = deg_to_rad(10.0);   // CFOV:  |α| ≤ 10°
  double npfov_alpha_max_rad = deg_to_rad(70.0);  // NPFOV: 10° < |α| ≤ 70°
  double fpfov_alpha_max_rad = deg_to_rad(90.0);  // FPFOV: 70° < |α| ≤ 90°
  double beta_max_rad = deg_to_rad(10.0);         // |β| ≤ 10° for the three above
  double ofov_theta_min_rad = deg_to_rad(90.0);   // OFOV: the body turned away beyond this
  int debounce_frames = 30;                       // §4.2: "remains 30 frames"
  double head_timeout_s = 0.5;                    // older observations count as absent
  double body_timeout_s = 0.5;
};

// ECM (paper §4.3, §6.4): the eye-contact state machine and its actions.
struct BehaviourConfig {
  std::string methods_file = "none";               // extra/changed methods (YAML); none = M1–M4
  double response_wait_s = 4.0;                    // §4.3 footnote 1
  double action_timeout_s = 5.0;                   // an action without completion ends here
  double ht_speed_rad_s = deg_to_rad(120.0);       // §4.3: HT at 120°/s
  double hs_amplitude_rad = deg_to_rad(30.0);      // §4.3: HS ±30°
  double hs_speed_rad_s = deg_to_rad(240.0);       // §4.3: HS at 240°/s
  double away_speed_rad_s = deg_to_rad(120.0);
  double rest_pan_rad = 0.0;                       // AWAY: pan relative to frames.robot_head
  double arrive_tolerance_rad = deg_to_rad(1.0);   // a waypoint is reached within this
  double gaze_end_timeout_s = 10.0;                // episode written at most this after AWARE
  double fault_settle_s = 0.5;                     // the FSM holds this long after a fault
};

// The virtual room of the paper's experiment (§6.2): seven paintings P1–P7 on an arc around the
// seated participant, covering about 180° of their view. Bearings are relative to the seat's
// facing (sim.person yaw), counter-clockwise (toward the person's left) positive. The defaults
// put P1 next to the moving head (CFOV), P2/P3 in NPFOV, P4/P5 in FPFOV and P6/P7 behind (OFOV)
// with frames.robot_head at the participant's right (config/sim.yaml), as §6.4(a) observed.
struct SimPaintingsConfig {
  static constexpr std::size_t kCount = 7;
  double distance_m = 2.0;  // from the participant's head
  double height_m = 1.25;   // centre height: "just above the eye level" (§6.2)
  std::array<double, kCount> bearing_rad{deg_to_rad(-67.0), deg_to_rad(-35.0),
                                         deg_to_rad(-10.0), deg_to_rad(6.0),
                                         deg_to_rad(14.0),  deg_to_rad(75.0),
                                         deg_to_rad(100.0)};
};

// The virtual participant's behaviour (docs/simulation.md).
struct SimParticipantConfig {
  double eye_height_m = 1.2;                     // seated eye height
  double head_turn_max_rad = deg_to_rad(45.0);   // head relative to body; beyond, the body turns
  double head_speed_rad_s = deg_to_rad(180.0);   // peak head turn rate
  double body_speed_rad_s = deg_to_rad(60.0);    // torso turn rate on the seat
  double dwell_mean_s = 4.0;                     // time on one painting: N(mean, sd) ≥ min
  double dwell_sd_s = 1.5;
  double dwell_min_s = 1.0;
  double latency_mean_s = 1.0;                   // action onset → start turning to the robot,
  double latency_sd_s = 0.4;                     //   N(mean, sd) clipped to [min, max]
  double latency_min_s = 0.5;                    //   (about 0.5–2 s)
  double latency_max_s = 2.0;
  double gaze_mean_s = 1.1;                      // gaze at the robot without a blink
  double gaze_sd_s = 0.1;                        //   (paper Table 3, M3: var 0.01)
  double gaze_blink_mean_s = 2.5;                // … when the robot blinks during the gaze
  double gaze_blink_sd_s = 0.36;                 //   (Table 3, M4: var 0.13)
};

// p(the participant responds | action, their situation), each action given that the earlier
// ones failed (derived from the paper's Table 2). Rows HT, HS, RT, BLINK (the order
// of behaviour's Action); columns CFOV, NPFOV, FPFOV, OFOV (the order of Situation). RT in CFOV
// and BLINK as an attention action have no data in the paper: assumed values.
struct SimResponseConfig {
  std::array<std::array<double, 4>, 4> probability{{
      {0.92, 0.84, 0.08, 0.08},  // HT
      {1.00, 0.50, 0.83, 0.09},  // HS
      {0.90, 0.00, 0.50, 0.90},  // RT
      {0.50, 0.10, 0.00, 0.00},  // BLINK
  }};
};

// The simulated head tracker (HDTM, paper §4.2 / Table 1: within 3°, ±90° of yaw).
struct SimHeadTrackerConfig {
  double noise_rad = deg_to_rad(3.0);     // σ of yaw, pitch and roll errors
  double noise_correlation_s = 0.3;       // errors are a Gauss–Markov process (0 = white)
  double position_noise_m = 0.01;         // σ of x, y, z
  double lost_beyond_rad = deg_to_rad(90.0);  // |yaw| relative to the camera beyond: lost
};

// The simulated cameras: the pose-level models (the head tracker's error process, the FDM's
// geometry), or the participant's head rendered and the real HDTM and FDM run on the images.
enum class SimCamera { kModel, kRendered };
struct SimConfig {
  std::uint64_t seed = 1;
  SimCamera camera = SimCamera::kModel;
  Situation situation = Situation::NPFOV;  // which painting group the participant attends to
  // The participant's seat: position and the direction the seated person faces.
  Pose2 person{1.2, 0.0, kPi};
  Pose2 static_head{0.79, -1.13, 0.0};  // the static robot head (SR, §6.2)
  double room_depth_m = 4.0;  // walls of the emulated room, centred on the laser's y
  double room_width_m = 5.0;
  double homing_s = 0.5;      // PTU emulator power-up homing time
  // The emulated PTU-D46-17's step mode: full step reaches the paper's 300°/s (Table 1) within
  // the factory PU of 2902 pos/s; half step, the factory mode, tops out at ≈ 149°/s.
  bool ptu_full_step = true;
  // The emulated unit's acceleration as it powers up (the lab saved it on the unit with DS):
  // 2000°/s² lets HS's 60° swing cruise at 240°/s. devices.ptu.accel_deg_s2 still overrides it.
  double ptu_accel_rad_s2 = deg_to_rad(2000.0);
  SimPaintingsConfig paintings;
  SimParticipantConfig participant;
  SimResponseConfig response;
  SimHeadTrackerConfig head_tracker;
};

struct Config {
  SessionConfig session;
  LoopConfig loop;
  QueueConfig queues;
  RecordConfig record;
  LoggingConfig logging;
  ConsoleConfig console;
  Ros2Config ros2;
  FramesConfig frames;
  DevicesConfig devices;
  BodyConfig body;
  VisionConfig vision;
  OutputConfig output;
  SrmConfig srm;
  BehaviourConfig behaviour;
  SimConfig sim;
};

// One validation problem, located in the source file.
struct ConfigIssue {
  std::string file;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based; 0 when unknown
  std::string key;  // dotted path, e.g. "loop.rate_hz"
  std::string message;  // what is wrong and what is allowed
  std::string to_string() const;
};

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<ConfigIssue> issues);
  const std::vector<ConfigIssue>& issues() const { return issues_; }

 private:
  std::vector<ConfigIssue> issues_;
};

// Parses and validates YAML text. `source` names the file in messages. Throws ConfigError with
// every problem found (unknown keys, wrong types, out-of-range values, YAML syntax).
Config parse_config(std::string_view yaml_text, const std::string& source);
// Reads a file and parses it; a missing or unreadable file is a ConfigError too.
Config load_config_file(const std::string& path);
// Why `s` cannot be an id (participant, session) that becomes part of a folder name, or empty
// when it can: 1–64 letters, digits, '_', '-', '.'.
std::string check_identifier(std::string_view s);
// Why `s` cannot be a device port (devices.*.port, eyecontactd --laser-port/--ptu-port), or
// empty when it can: an absolute device path, none, or tcp:HOST:PORT with PORT in 1–65535.
std::string check_device_port(std::string_view s);

// console.bind and `--console`: [ADDRESS:]PORT, ADDRESS an IPv4 address (default 127.0.0.1),
// PORT 0–65535 (0: any free port, the one taken is printed). Nothing when `s` is not such a
// value (check_console_bind says why); "none" is handled by the caller (the console is off).
struct ConsoleBind {
  std::string address = "127.0.0.1";
  int port = 0;
};
std::optional<ConsoleBind> parse_console_bind(std::string_view s);
// Why `s` cannot be console.bind, or empty when it can (none, PORT or ADDRESS:PORT).
std::string check_console_bind(std::string_view s);

// Whether the config runs the person camera's head tracker: vision.source camera with a
// vision.camera.device that is not none.
bool camera_head_configured(const Config& config);
// Whether it runs the FDM: vision.fdm.device is not none.
bool fdm_configured(const Config& config);

// An IPv4 address (length 32) or prefix, host byte order.
struct Ipv4Prefix {
  std::uint32_t address = 0;
  int length = 32;
  bool contains(std::uint32_t host_order_address) const {
    const std::uint32_t mask = length == 0 ? 0u : ~std::uint32_t{0} << (32 - length);
    return (host_order_address & mask) == (address & mask);
  }
  bool loopback() const { return length >= 8 && (address >> 24) == 127; }
  std::string text() const;  // "10.0.0.7" or "10.0.0.0/24"
};
// vision.udp.allow_from: one or more A.B.C.D or A.B.C.D/N (N 0–32), separated by commas (spaces
// around them allowed). Nothing when `s` is not such a list; check_ipv4_prefixes says why.
std::optional<std::vector<Ipv4Prefix>> parse_ipv4_prefixes(std::string_view s);
std::string check_ipv4_prefixes(std::string_view s);

// The effective configuration as YAML, with every key (what a session folder keeps).
std::string emit_config(const Config& config);

}  // namespace eyecontact
