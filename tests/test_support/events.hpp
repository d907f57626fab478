#pragma once
// Reading a session's record in tests: the whole file, or one JSON object per line.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace eyecontact::test_support {

inline std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every line parsed; a line that is not JSON throws (the record must be whole).
inline std::vector<nlohmann::json> read_events(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<nlohmann::json> out;
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

// The records of a file being written: whole lines only (the daemon may be writing the next one).
inline std::vector<nlohmann::json> records_so_far(const std::filesystem::path& file) {
  const std::string text = slurp(file);
  std::vector<nlohmann::json> out;
  std::size_t pos = 0;
  for (std::size_t nl; (nl = text.find('\n', pos)) != std::string::npos; pos = nl + 1) {
    nlohmann::json j = nlohmann::json::parse(text.substr(pos, nl - pos), nullptr, false);
    if (!j.is_discarded()) out.push_back(std::move(j));
  }
  return out;
}

// Polls the file until a record satisfies `pred`: that record, or nullopt after `timeout`.
template <class Pred>
std::optional<nlohmann::json> wait_for_record(const std::filesystem::path& file,
                                              std::chrono::milliseconds timeout, Pred pred) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    for (const auto& e : records_so_far(file))
      if (pred(e)) return e;
    if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace eyecontact::test_support
