#pragma once
// Record: one line of the experiment record events.jsonl (format in docs/daemon.md, "The
// experiment record"), built in a fixed buffer so that the 30 Hz tick can make one without touching the
// heap. Fields are appended in order; strings are JSON-escaped; non-finite numbers become null.
// A record that does not fit its buffer is marked overflowed and the writer counts it as lost
// (it is never cut silently).
//
//   Record r(t_s, "state");
//   r.field("from", "IDLE").field("to", "OBSERVE");
//   writer.submit(r);

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace eyecontact {

class Record {
 public:
  static constexpr std::size_t kCapacity = 2000;

  Record() = default;  // an empty record (len 0), for queue slots
  Record(double t_s, std::string_view type);

  Record& field(std::string_view key, double value, int decimals = 4);
  Record& field(std::string_view key, std::int64_t value);
  Record& field(std::string_view key, int value) { return field(key, std::int64_t{value}); }
  Record& field(std::string_view key, std::uint64_t value);
  Record& field(std::string_view key, bool value);
  Record& field(std::string_view key, std::string_view value);
  Record& field(std::string_view key, const char* value) {
    return field(key, std::string_view(value));
  }
  Record& null_field(std::string_view key);
  // Pre-formatted JSON value (an object or array made elsewhere); the caller vouches for it.
  Record& raw_field(std::string_view key, std::string_view json);

  Record& begin_array(std::string_view key);
  Record& element(std::string_view value);  // a string element
  Record& element(double value, int decimals = 4);
  Record& end_array();
  Record& begin_object(std::string_view key);
  Record& end_object();

  // The finished line, "{...}\n". Valid until the record is modified.
  std::string_view line();
  bool overflowed() const { return overflowed_; }
  std::string_view type() const { return {type_.data(), type_len_}; }

 private:
  void put(std::string_view s);
  void put(char c);
  void put_string(std::string_view s);
  void put_key(std::string_view key);
  void put_double(double v, int decimals);
  void separator();

  std::array<char, kCapacity> buf_{};
  std::uint16_t len_ = 0;
  std::uint8_t depth_ = 0;
  bool overflowed_ = false;
  bool closed_ = false;
  std::uint16_t need_comma_ = 0;  // bit per nesting depth
  std::array<char, 24> type_{};
  std::uint8_t type_len_ = 0;
};

}  // namespace eyecontact
