#pragma once
// Methods as data (paper §6.4): a method is, per viewing situation, a ladder of
// attention-capture actions tried one after another (each after the previous one failed to get a
// gaze crossing within the wait), plus how the robot shows awareness after a crossing. The FSM
// (fsm.hpp) knows no method by name: adding an M5 is a YAML entry, never code.
//
// YAML format (its own file or node; the daemon config keeps only the method's name):
//
//   methods:
//     M5:
//       awareness: BLINK        # BLINK | WAIT (WAIT = stay still, no blink; M3)
//       awareness_s: 3.0        # optional, default 3 s (paper §6.4 "about 3s")
//       ladder: [HT, HS, RT]    # optional: the ladder of every situation
//       situations:             # optional: per-situation ladders replacing `ladder`
//         OFOV: [RT]            #   keys CFOV, NPFOV, FPFOV, OFOV; [] = never act there
//
// Ladder actions: HT, HS, RT, BLINK. UNKNOWN never has a ladder: no action is started there.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "eyecontact/core/config.hpp"

namespace eyecontact {

// One concept, one name: these strings are the `action` field of records.
enum class Action : std::uint8_t { HT, HS, RT, BLINK, AWAY };
std::string_view to_string(Action a);
std::optional<Action> parse_action(std::string_view s);

enum class Awareness : std::uint8_t { BLINK, WAIT };
std::string_view to_string(Awareness a);
std::optional<Awareness> parse_awareness(std::string_view s);

constexpr std::size_t kSituationCount = 5;  // CFOV, NPFOV, FPFOV, OFOV, UNKNOWN
constexpr std::size_t situation_index(Situation s) { return static_cast<std::size_t>(s); }

struct MethodSpec {
  std::string name;
  // Indexed by situation_index(); the UNKNOWN entry stays empty.
  std::array<std::vector<Action>, kSituationCount> ladders{};
  Awareness awareness = Awareness::BLINK;
  double awareness_s = 3.0;  // paper §6.4: blink "about 3s" / M3 "waits about 3s"

  const std::vector<Action>& ladder(Situation s) const { return ladders[situation_index(s)]; }
};

struct MethodTable {
  std::vector<MethodSpec> methods;

  const MethodSpec* find(std::string_view name) const;
  // Adds or replaces (by name).
  void put(MethodSpec spec);
};

// Defaults (paper §6.4): M1 HT; M2 HT→HS; M3 HT→HS→RT awareness WAIT; M4 HT→HS→RT awareness BLINK;
// the same ladder in every situation (the paper's M3 and M4 share their capture plan).
MethodTable default_method_table();

// Parses the YAML above. Methods from the text are added to `base` (replacing same-named ones),
// so a study file need only hold its new or changed methods. Throws ConfigError listing every
// problem with file (`source`), line, column and key path (e.g. "methods.M5.situations.OFOV[1]").
MethodTable load_method_table(std::string_view yaml_text, const std::string& source,
                              MethodTable base = default_method_table());
MethodTable load_method_table_file(const std::string& path,
                                   MethodTable base = default_method_table());

}  // namespace eyecontact
