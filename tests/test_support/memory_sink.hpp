#pragma once
// A RecordSink that keeps the lines in memory (single-threaded tests only).

#include <string>
#include <vector>

#include "eyecontact/core/record_sink.hpp"

namespace eyecontact::test_support {

class MemorySink final : public RecordSink {
 public:
  bool submit(Record& r) override {
    if (r.overflowed()) return false;
    lines.emplace_back(r.line());
    return true;
  }
  std::vector<std::string> lines;
};

}  // namespace eyecontact::test_support
