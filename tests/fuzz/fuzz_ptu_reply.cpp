// libFuzzer target for the PTU-D46 codec, both sides of the wire (docs/protocols.md Part B). Bytes from
// a serial line are outside input: no byte sequence may crash, hang or hit UB.
//
// 1. Host ReplyParser: the whole input at once and in input-derived chunks must give the same
//    events (the parser decides per byte, so chunking is invisible).
// 2. Device side: the input as host commands into PtuModel (with faults and time steps taken
//    from the input), and whatever the model answers back into a ReplyParser.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "eyecontact/devices/ptu/device_codec.hpp"
#include "eyecontact/devices/ptu/host_codec.hpp"
#include "eyecontact/devices/ptu/model.hpp"

namespace {

using eyecontact::Nanos;
namespace ptu = eyecontact::ptu;

bool same(const ptu::Reply& a, const ptu::Reply& b) {
  return a.kind == b.kind && a.value == b.value && a.text == b.text && a.error == b.error &&
         a.axes == b.axes;
}

void fuzz_host_parser(std::string_view data) {
  ptu::ReplyParser whole;
  std::vector<ptu::Reply> a;
  whole.feed(data, a);
  whole.flush_pending(a);

  ptu::ReplyParser chunked;
  std::vector<ptu::Reply> b;
  std::size_t i = 0;
  while (i < data.size()) {
    const std::size_t n = 1 + static_cast<unsigned char>(data[i]) % 7;
    const std::size_t take = n < data.size() - i ? n : data.size() - i;
    chunked.feed(data.substr(i, take), b);
    i += take;
  }
  chunked.flush_pending(b);
  if (a.size() != b.size()) std::abort();
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!same(a[k], b[k])) std::abort();
  }
}

void fuzz_device_side(std::string_view data) {
  if (data.size() < 4) return;
  const auto b0 = static_cast<unsigned char>(data[0]);
  const auto b1 = static_cast<unsigned char>(data[1]);
  data.remove_prefix(2);

  ptu::Params params;
  params.reset_duration = std::chrono::milliseconds(50 + (b0 & 0x0f) * 10);
  params.power_up_homing = (b0 & 0x10) ? std::chrono::milliseconds(30) : Nanos{0};
  params.power_up_banner = (b0 & 0x20) != 0;
  params.factory_echo = (b0 & 0x40) != 0;
  params.max_output_bytes = 4096;
  ptu::Faults faults;
  faults.seed = b1;
  faults.garbage_line_probability = (b1 & 0x01) ? 0.2 : 0.0;
  faults.drop_byte_probability = (b1 & 0x02) ? 0.1 : 0.0;
  faults.startup_busy = (b1 & 0x04) != 0;
  if (b1 & 0x08) faults.unsolicited_after = std::chrono::milliseconds(20);

  ptu::PtuModel model(params, faults);
  ptu::ReplyParser parser;
  std::vector<ptu::Reply> replies;
  Nanos t{0};
  // Chunks of host bytes separated by time steps: a `~` byte advances time by the next byte in
  // milliseconds, so the fuzzer can reach moves, blocked `A`, resets and hard stops.
  std::size_t i = 0;
  std::string chunk;
  while (i < data.size()) {
    const char c = data[i++];
    if (c == '~' && i < data.size()) {
      model.receive(chunk, t);
      chunk.clear();
      t += std::chrono::milliseconds(static_cast<unsigned char>(data[i++]) * 8);
      model.advance(t);
    } else {
      chunk.push_back(c);
    }
    parser.feed(model.take_output(), replies);
    replies.clear();
  }
  model.receive(chunk, t);
  model.advance(t + std::chrono::seconds(20));
  parser.feed(model.take_output(), replies);

  // The device tokenizer on its own, on the raw bytes.
  ptu::CommandTokenizer tok;
  for (const char c : data) (void)tok.push(c);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  const std::string_view data(reinterpret_cast<const char*>(bytes), size);
  fuzz_host_parser(data);
  fuzz_device_side(data);
  return 0;
}
