// The bridge's IDL (ros2/idl/) against the message definitions it is written from: the public
// ROS 2 ones (their field lists in tests/data/ros2/common_interfaces/fields.txt) and
// eyecontact_msgs (ros2/eyecontact_msgs/msg/*.msg). Each struct must have the fields of its
// .msg, in order, with the IDL type ROS 2's own .msg → IDL mapping gives, and the name ROS 2
// gives it on the DDS wire (module <pkg>::msg::dds_, type <Type>_).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const fs::path kSource = EYECONTACT_SOURCE_DIR;

using Fields = std::vector<std::pair<std::string, std::string>>;  // type, name

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// A .msg type as "pkg/Type" (the package's own types and Header spelled out), primitives as
// they are; arrays keep "[]".
std::string msg_type(std::string t, const std::string& pkg) {
  std::string array;
  if (t.size() > 2 && t.compare(t.size() - 2, 2, "[]") == 0) {
    array = "[]";
    t.resize(t.size() - 2);
  }
  if (t == "Header") t = "std_msgs/Header";
  else if (t.find('/') == std::string::npos && std::isupper(static_cast<unsigned char>(t[0])))
    t = pkg + "/" + t;
  return t + array;
}

// Field lines of a .msg: "type name" (constants, comments and default values dropped).
Fields msg_fields(const std::string& text, const std::string& pkg) {
  Fields f;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    line = trim(line.substr(0, line.find('#')));
    if (line.empty() || line.find('=') != std::string::npos) continue;
    std::istringstream w(line);
    std::string type, name;
    w >> type >> name;
    f.emplace_back(msg_type(type, pkg), name);
  }
  return f;
}

// The IDL primitive types as ROS 2 maps them from .msg (rosidl: float64 → double, …).
std::string idl_to_msg(std::string t) {
  static const std::map<std::string, std::string> prim = {
      {"double", "float64"}, {"float", "float32"}, {"boolean", "bool"}, {"int32", "int32"},
      {"uint32", "uint32"},  {"string", "string"}, {"int8", "int8"},   {"uint8", "uint8"}};
  std::string array;
  static const std::regex seq(R"(sequence\s*<\s*(.+?)\s*>)");
  std::smatch m;
  if (std::regex_match(t, m, seq)) {
    t = m[1];
    array = "[]";
  }
  if (const auto it = prim.find(t); it != prim.end()) return it->second + array;
  static const std::regex scoped(R"((\w+)::msg::dds_::(\w+)_)");
  if (std::regex_match(t, m, scoped)) return std::string(m[1]) + "/" + std::string(m[2]) + array;
  return "?" + t;
}

struct IdlStruct {
  std::string pkg, type;  // from the modules and the struct's name (without the trailing _)
  bool wire_name = false;  // module path <pkg>::msg::dds_ and a name ending in _
  Fields fields;
};

IdlStruct idl_struct(const std::string& text) {
  IdlStruct s;
  static const std::regex modules(R"(module\s+(\w+)\s*\{\s*module\s+msg\s*\{\s*module\s+dds_\s*\{)");
  std::smatch m;
  if (std::regex_search(text, m, modules)) s.pkg = m[1];
  static const std::regex st(R"(struct\s+(\w+)\s*\{([^}]*)\})");
  if (!std::regex_search(text, m, st)) return s;
  std::string name = m[1];
  s.wire_name = !s.pkg.empty() && name.size() > 1 && name.back() == '_';
  if (s.wire_name) name.pop_back();
  s.type = name;
  std::istringstream body{std::string(m[2])};
  std::string member;
  while (std::getline(body, member, ';')) {
    std::string line;
    std::istringstream lines(member);
    std::string joined;
    while (std::getline(lines, line)) joined += " " + line.substr(0, line.find("//"));
    joined = trim(joined);
    if (joined.empty()) continue;
    const auto sp = joined.find_last_of(" \t");
    s.fields.emplace_back(idl_to_msg(trim(joined.substr(0, sp))), trim(joined.substr(sp + 1)));
  }
  return s;
}

std::map<std::string, Fields> expected_definitions() {
  std::map<std::string, Fields> defs;
  // The public ROS 2 types.
  std::istringstream in(read(kSource / "tests/data/ros2/common_interfaces/fields.txt"));
  std::string line, current, text;
  auto flush = [&] {
    if (!current.empty()) defs[current] = msg_fields(text, current.substr(0, current.find('/')));
    text.clear();
  };
  while (std::getline(in, line)) {
    if (line.rfind("== ", 0) == 0) {
      flush();
      current = trim(line.substr(3));
    } else {
      text += line + "\n";
    }
  }
  flush();
  // eyecontact_msgs, from the package's own .msg files.
  for (const auto& e : fs::directory_iterator(kSource / "ros2/eyecontact_msgs/msg"))
    if (e.path().extension() == ".msg")
      defs["eyecontact_msgs/" + e.path().stem().string()] =
          msg_fields(read(e.path()), "eyecontact_msgs");
  return defs;
}

TEST(Ros2Idl, EveryStructMatchesItsMsgDefinition) {
  const auto defs = expected_definitions();
  ASSERT_GE(defs.size(), 18U);
  std::size_t checked = 0;
  for (const auto& e : fs::recursive_directory_iterator(kSource / "ros2/idl")) {
    if (e.path().extension() != ".idl") continue;
    const fs::path rel = fs::relative(e.path(), kSource / "ros2/idl");
    SCOPED_TRACE(rel.string());
    const IdlStruct s = idl_struct(read(e.path()));
    EXPECT_TRUE(s.wire_name) << "module <pkg>::msg::dds_ and a type <Type>_";
    // The file's place names the type: <pkg>/msg/<Type>.idl.
    EXPECT_EQ(rel.parent_path().string(), s.pkg + "/msg");
    EXPECT_EQ(rel.stem().string(), s.type);
    const auto it = defs.find(s.pkg + "/" + s.type);
    ASSERT_NE(it, defs.end()) << "no .msg definition for " << s.pkg << "/" << s.type;
    EXPECT_EQ(s.fields, it->second);
    ++checked;
  }
  EXPECT_EQ(checked, defs.size()) << "an .msg definition without its IDL";
}

TEST(Ros2Idl, TheCheckerSeesAMistake) {
  // A swapped pair of fields and a float32 written as double do not pass.
  const IdlStruct s = idl_struct(R"(module sensor_msgs { module msg { module dds_ {
    struct LaserScan_ { std_msgs::msg::dds_::Header_ header; float angle_max; float angle_min;
      double angle_increment; }; }; }; };)");
  EXPECT_TRUE(s.wire_name);
  const Fields want = msg_fields("Header header\nfloat32 angle_min\nfloat32 angle_max\n"
                                 "float32 angle_increment\n", "sensor_msgs");
  EXPECT_EQ(s.fields.size(), 4U);
  EXPECT_NE(s.fields, want);
  EXPECT_EQ(s.fields[0], want[0]);
  EXPECT_EQ(s.fields[3].first, "float64");
  EXPECT_FALSE(idl_struct("module a { struct T { long x; }; };").wire_name);
}

TEST(Ros2Idl, MsgPackageListsEveryMessage) {
  // ros2/eyecontact_msgs/CMakeLists.txt (what colcon builds) names every .msg file.
  const std::string cmake = read(kSource / "ros2/eyecontact_msgs/CMakeLists.txt");
  for (const auto& e : fs::directory_iterator(kSource / "ros2/eyecontact_msgs/msg"))
    EXPECT_NE(cmake.find("\"msg/" + e.path().filename().string() + "\""), std::string::npos)
        << e.path().filename();
}

}  // namespace
