// libFuzzer target: arbitrary bytes into every SCIP 2.0 parser of outside input
// (docs/protocols.md A2..A7). Must never crash, hang or trip ASan/UBSan.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "eyecontact/devices/scip/reply_parser.hpp"
#include "eyecontact/devices/scip/request.hpp"
#include "eyecontact/devices/scip/urg_model.hpp"

using namespace eyecontact;
using namespace eyecontact::scip;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // First byte: the chunk size the transport delivers (1..32), so framing across reads is
  // exercised too.
  const std::size_t chunk = 1 + (data[0] & 0x1F);
  const std::span<const char> bytes(reinterpret_cast<const char*>(data + 1), size - 1);

  // Host side: replies and every decoder.
  ReplyParser parser;
  LaserScan scan;
  std::uint64_t delivered = 0;
  for (std::size_t i = 0; i < bytes.size(); i += chunk) {
    parser.feed_all(bytes.subspan(i, std::min(chunk, bytes.size() - i)), [&](const Reply& r) {
      ++delivered;
      ScanInfo info;
      if (decode_scan(r, scan, &info) == DecodeError::kNone && scan.count > LaserScan::kMaxSteps) {
        __builtin_trap();
      }
      (void)decode_vv(r);
      (void)decode_pp(r);
      (void)decode_ii(r);
      (void)decode_tm1(r);
      (void)r.status().classify();
    });
  }
  if (delivered != parser.stats().replies) __builtin_trap();

  // Sensor side: framing + request parsing, standalone and through the device model.
  RequestFramer framer;
  framer.feed(bytes, [](std::string_view line) { (void)parse_request(line); });
  ConstantRange scene(1234);
  UrgModelConfig cfg;
  cfg.boot_in_scip2 = (data[0] & 0x80) != 0;
  UrgModel model(cfg, scene);
  Nanos now{0};
  for (std::size_t i = 0; i < bytes.size(); i += chunk) {
    now += std::chrono::milliseconds(37);
    model.receive(bytes.subspan(i, std::min(chunk, bytes.size() - i)), now);
  }
  model.advance(now + std::chrono::seconds(1));
  // Feed the model's answers back to a host parser: echoes of arbitrary bytes are fair game.
  const std::string out = model.take_output();
  ReplyParser check;
  check.feed_all(std::span<const char>(out), [&](const Reply& r) { (void)decode_scan(r, scan); });
  return 0;
}
