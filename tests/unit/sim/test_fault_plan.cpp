// --sim-fault plans (issue 9): the text form, its errors, the overlap check.
#include <gtest/gtest.h>

#include "eyecontact/sim/fault_plan.hpp"

namespace eyecontact::sim {
namespace {

TEST(FaultPlan, ParsesDeviceKindStartAndDuration) {
  std::string err;
  auto f = parse_planned_fault("laser:unplug@30+2.5", &err);
  ASSERT_TRUE(f) << err;
  EXPECT_EQ(f->device, PlannedFault::Device::kLaser);
  EXPECT_EQ(f->kind, PlannedFault::Kind::kUnplug);
  EXPECT_DOUBLE_EQ(f->at_s, 30.0);
  EXPECT_DOUBLE_EQ(f->for_s, 2.5);
  f = parse_planned_fault("ptu:garbage@7", &err);
  ASSERT_TRUE(f) << err;
  EXPECT_EQ(f->device, PlannedFault::Device::kPtu);
  EXPECT_EQ(f->kind, PlannedFault::Kind::kGarbage);
  EXPECT_DOUBLE_EQ(f->for_s, 1.0) << "the default duration";
  f = parse_planned_fault("ptu:silence@0.5+0.25", &err);
  ASSERT_TRUE(f) << err;
  EXPECT_EQ(f->kind, PlannedFault::Kind::kSilence);
}

TEST(FaultPlan, ErrorsNameTheProblemAndTheAllowedValues) {
  struct Case {
    const char* text;
    const char* says;
  };
  for (const Case& c : {Case{"laser:unplug", "expected DEVICE:KIND@START"},
                        Case{"camera:unplug@3", "unknown device 'camera'"},
                        Case{"laser:melt@3", "unknown fault 'melt'"},
                        Case{"ptu:silence@-1", "the start"},
                        Case{"ptu:silence@5+0", "the duration"},
                        Case{"ptu:silence@5+", "the duration"},
                        Case{"laser:unplug@x", "the start"},
                        Case{"laser:unplug@nan", "the start"},
                        Case{"laser@3:unplug", "expected DEVICE:KIND@START"}}) {
    std::string err;
    EXPECT_FALSE(parse_planned_fault(c.text, &err)) << c.text;
    EXPECT_NE(err.find(c.says), std::string::npos) << c.text << ": " << err;
    EXPECT_NE(err.find("laser|ptu"), std::string::npos) << err;
    EXPECT_NE(err.find("unplug|silence|garbage"), std::string::npos) << err;
  }
}

TEST(FaultPlan, SortsByStartAndRefusesOverlapsOfOneDevice) {
  std::string err;
  auto a = *parse_planned_fault("ptu:unplug@20+3", &err);
  auto b = *parse_planned_fault("laser:silence@21+3", &err);
  auto c = *parse_planned_fault("ptu:garbage@5", &err);
  auto plan = make_fault_plan({a, b, c}, &err);
  ASSERT_TRUE(plan) << err;
  ASSERT_EQ(plan->size(), 3u);
  EXPECT_DOUBLE_EQ((*plan)[0].at_s, 5.0);
  EXPECT_DOUBLE_EQ((*plan)[1].at_s, 20.0);
  EXPECT_DOUBLE_EQ((*plan)[2].at_s, 21.0);
  auto d = *parse_planned_fault("ptu:silence@22", &err);
  EXPECT_FALSE(make_fault_plan({a, d}, &err));
  EXPECT_NE(err.find("overlap"), std::string::npos) << err;
  auto e = *parse_planned_fault("ptu:silence@23", &err);  // starts as the unplug ends
  EXPECT_TRUE(make_fault_plan({a, e}, &err)) << err;
}

}  // namespace
}  // namespace eyecontact::sim
