// Methods as data (paper §6.4): the defaults, an M5 from YAML, and errors that name the
// file, line and key.

#include <gtest/gtest.h>

#include "eyecontact/behaviour/method_table.hpp"

namespace eyecontact {
namespace {

using enum Action;

TEST(MethodTable, SpecDefaults) {
  const MethodTable t = default_method_table();
  const std::vector<Action> m3{HT, HS, RT};
  for (Situation s : {Situation::CFOV, Situation::NPFOV, Situation::FPFOV, Situation::OFOV}) {
    EXPECT_EQ(t.find("M1")->ladder(s), std::vector<Action>{HT});
    EXPECT_EQ(t.find("M2")->ladder(s), (std::vector<Action>{HT, HS}));
    EXPECT_EQ(t.find("M3")->ladder(s), m3);
    EXPECT_EQ(t.find("M4")->ladder(s), m3);
  }
  EXPECT_TRUE(t.find("M4")->ladder(Situation::UNKNOWN).empty());
  EXPECT_EQ(t.find("M1")->awareness, Awareness::BLINK);
  EXPECT_EQ(t.find("M3")->awareness, Awareness::WAIT);
  EXPECT_EQ(t.find("M4")->awareness, Awareness::BLINK);
  EXPECT_DOUBLE_EQ(t.find("M3")->awareness_s, 3.0);
  EXPECT_EQ(t.find("M5"), nullptr);
}

TEST(MethodTable, M5FromYamlAddsToTheDefaults) {
  const MethodTable t = load_method_table(R"(
methods:
  M5:
    awareness: BLINK
    awareness_s: 2.5
    situations:
      OFOV: [RT]
      CFOV: []
    ladder: [HT, HS, RT]
  M1:
    awareness: WAIT
    ladder: [HS]
)",
                                          "study.yaml");
  const MethodSpec* m5 = t.find("M5");
  ASSERT_NE(m5, nullptr);
  EXPECT_EQ(m5->ladder(Situation::OFOV), std::vector<Action>{RT});  // situations beat ladder
  EXPECT_TRUE(m5->ladder(Situation::CFOV).empty());
  EXPECT_EQ(m5->ladder(Situation::NPFOV), (std::vector<Action>{HT, HS, RT}));
  EXPECT_DOUBLE_EQ(m5->awareness_s, 2.5);
  EXPECT_EQ(t.find("M1")->awareness, Awareness::WAIT);  // replaced
  EXPECT_EQ(t.find("M1")->ladder(Situation::FPFOV), std::vector<Action>{HS});
  EXPECT_NE(t.find("M4"), nullptr);  // kept
}

ConfigError load_error(const char* yaml) {
  try {
    load_method_table(yaml, "study.yaml");
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return ConfigError({});
}

TEST(MethodTable, ErrorsNameFileLineAndKey) {
  const ConfigError e = load_error(
      "methods:\n"            // 1
      "  M5:\n"               // 2
      "    awareness: NOD\n"  // 3
      "    ladder: [HT, XX]\n"  // 4
      "    colour: red\n"     // 5
      "    situations:\n"     // 6
      "      UNKNOWN: [HT]\n"  // 7
      "      OFOV: [AWAY]\n"   // 8
      "    awareness_s: 99\n");  // 9
  const auto& is = e.issues();
  ASSERT_EQ(is.size(), 6u) << e.what();
  auto find = [&](const std::string& key) -> const ConfigIssue* {
    for (const auto& i : is)
      if (i.key == key) return &i;
    return nullptr;
  };
  struct Want {
    const char* key;
    int line;
    const char* text;
  };
  for (const Want& w : {Want{"methods.M5.awareness", 3, "NOD"},
                        Want{"methods.M5.ladder[1]", 4, "XX"},
                        Want{"methods.M5.colour", 5, "unknown key"},
                        Want{"methods.M5.situations.UNKNOWN", 7, "unknown situation"},
                        Want{"methods.M5.situations.OFOV[0]", 8, "AWAY"},
                        Want{"methods.M5.awareness_s", 9, "out of range"}}) {
    const ConfigIssue* i = find(w.key);
    ASSERT_NE(i, nullptr) << w.key << " in\n" << e.what();
    EXPECT_EQ(i->file, "study.yaml");
    EXPECT_EQ(i->line, w.line) << w.key;
    EXPECT_NE(i->message.find(w.text), std::string::npos) << i->message;
    EXPECT_NE(std::string(e.what()).find(std::string("study.yaml:") + std::to_string(w.line)),
              std::string::npos);
  }
}

TEST(MethodTable, StructuralErrors) {
  EXPECT_EQ(load_error("methods:\n  M5:\n    awareness: BLINK\n").issues().at(0).key, "methods.M5");
  EXPECT_EQ(load_error("methods: [M1]\n").issues().at(0).key, "methods");
  EXPECT_EQ(load_error("method:\n  M5: {ladder: [HT]}\n").issues().at(0).key, "method");
  EXPECT_EQ(load_error("methods:\n  M5: {ladder: HT}\n").issues().at(0).key, "methods.M5.ladder");
  EXPECT_EQ(load_error("methods:\n  M5: {ladder: [HT, HT, HT, HT, HT, HT, HT, HT, HT]}\n")
                .issues()
                .at(0)
                .key,
            "methods.M5.ladder");
  const ConfigError syntax = load_error("methods:\n  M5: {ladder: [HT\n");
  EXPECT_GT(syntax.issues().at(0).line, 0);
  EXPECT_NE(syntax.issues().at(0).message.find("YAML syntax"), std::string::npos);
}

TEST(MethodTable, EmptyTextGivesTheDefaults) {
  EXPECT_EQ(load_method_table("", "empty.yaml").methods.size(), 4u);
}

}  // namespace
}  // namespace eyecontact
