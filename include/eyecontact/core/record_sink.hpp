#pragma once
// Where records go. The RecordWriter is the real one; tests may collect records in memory.

#include "eyecontact/core/record.hpp"

namespace eyecontact {

class RecordSink {
 public:
  virtual ~RecordSink() = default;
  // Lock-free and non-blocking in every implementation used on a real-time thread.
  virtual bool submit(Record& record) = 0;
};

}  // namespace eyecontact
