// SCIP 2.0 decode cost (docs/protocols.md A7): a full URG-04LX MD block, 682 steps (44..725), 2137
// bytes. The laser thread does this 10 times a second; the budget is well under 20 µs.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "eyecontact/devices/scip/reply_encoder.hpp"
#include "eyecontact/devices/scip/reply_parser.hpp"
#include "eyecontact/devices/scip/urg04lx.hpp"

namespace {

using namespace eyecontact;
using namespace eyecontact::scip;

std::string full_md_block() {
  std::vector<std::uint16_t> values(kUrg04lxMeasuredSteps);
  for (std::size_t i = 0; i < values.size(); ++i) {
    values[i] = static_cast<std::uint16_t>(20 + (i * 37) % 5580);
  }
  std::string out;
  append_scan_reply(out, "MD0044072501000", kStatusScanData, 123456, values, 3);
  return out;
}

// Parser (line framing + sums) and decoder together: bytes in, LaserScan out.
void BM_ParseAndDecodeFullMdBlock(benchmark::State& state) {
  const std::string block = full_md_block();
  ReplyParser parser;
  LaserScan scan;
  for (auto _ : state) {
    parser.feed(std::span<const char>(block));
    const DecodeError e = decode_scan(parser.reply(), scan);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(scan.ranges_mm.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(block.size()));
}
BENCHMARK(BM_ParseAndDecodeFullMdBlock);

// The decoder alone, on an already framed reply.
void BM_DecodeFullMdBlock(benchmark::State& state) {
  const std::string block = full_md_block();
  ReplyParser parser;
  parser.feed(std::span<const char>(block));
  LaserScan scan;
  for (auto _ : state) {
    const DecodeError e = decode_scan(parser.reply(), scan);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(scan.ranges_mm.data());
  }
}
BENCHMARK(BM_DecodeFullMdBlock);

// The emulator side: encoding one full block.
void BM_EncodeFullMdBlock(benchmark::State& state) {
  std::vector<std::uint16_t> values(kUrg04lxMeasuredSteps, 1500);
  std::string out;
  out.reserve(4096);
  for (auto _ : state) {
    out.clear();
    append_scan_reply(out, "MD0044072501000", kStatusScanData, 123456, values, 3);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_EncodeFullMdBlock);

}  // namespace
