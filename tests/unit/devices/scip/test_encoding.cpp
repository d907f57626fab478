// Byte-exact checks against the worked examples of docs/protocols.md A2/A3/A4.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "eyecontact/devices/scip/encoding.hpp"
#include "eyecontact/devices/scip/status.hpp"
#include "eyecontact/devices/scip/urg04lx.hpp"

namespace eyecontact::scip {
namespace {

std::string enc(std::uint32_t v, int width) {
  std::string s(static_cast<std::size_t>(width), '?');
  encode(v, width, s.data());
  return s;
}

TEST(ScipSum, WorkedExamplesOfA2) {
  EXPECT_EQ(sum("00"), 'P');          // "00P"
  EXPECT_EQ(sum("99"), 'b');          // "99b"
  EXPECT_EQ(sum("0E"), 'e');          // "0Ee"
  EXPECT_EQ(sum("DMIN:20"), '4');     // "DMIN:20;4" — the ';' is excluded
  EXPECT_NE(sum("DMIN:20;"), '4');    // ... and including it would not give '4'
  EXPECT_EQ(sum("0N90"), 'W');        // timestamp "0N90W"
  EXPECT_EQ(sum("0?X0CB1Dh"), 'I');   // 9-char data block
  EXPECT_EQ(sum("01>8"), 'G');        // TM1 5000 ms → "01>8G" (A5)
}

TEST(ScipSum, AlwaysInEncodedRange) {
  std::mt19937 rng(7);
  for (int i = 0; i < 1000; ++i) {
    std::string s(static_cast<std::size_t>(rng() % 70), ' ');
    for (char& c : s) c = static_cast<char>(rng() % 256);
    const char c = sum(s);
    EXPECT_TRUE(is_encoded_char(c)) << static_cast<int>(c);
  }
}

TEST(ScipSum, A6InfoLinesReproduceTheirSums) {
  // label:value, expected sum (A6; sums exclude ';').
  const std::pair<const char*, char> lines[] = {
      {"VEND:Hokuyo Automatic Co.,Ltd.", '['},
      {"PROD:SOKUIKI Sensor URG-04LX", '['},
      {"FIRM:3.1.00(18/Jan./2007)", '`'},
      {"PROT:SCIP 2.0", 'N'},
      {"SERI:H0614967", 'V'},
      {"MODL:URG-04LX(Hokuyo Automatic Co.,Ltd.)", 'N'},
      {"DMIN:20", '4'},
      {"DMAX:5600", '_'},
      {"ARES:1024", '\\'},
      {"AMIN:44", '7'},
      {"AMAX:725", 'o'},
      {"AFRT:384", '6'},
      {"SCAN:600", 'e'},
      {"LASR:OFF", '7'},
      {"SCSP:Initial(600[rpm])<-Default setting by user", 'A'},
      {"MESM:IDLE", ':'},
      {"SBPS:19200[bps]<-Default setting by user", 'A'},
      {"TIME:081615", 'N'},
      {"STAT:Sensor works well.", '8'},
  };
  for (const auto& [text, s] : lines) EXPECT_EQ(sum(text), s) << text;
}

TEST(ScipEncoding, WorkedExamplesOfA4) {
  EXPECT_EQ(enc(1234, 2), "CB");
  EXPECT_EQ(enc(5432, 3), "1Dh");
  EXPECT_EQ(enc(16'000'000, 4), "m2@0");
  EXPECT_EQ(enc(1000, 3), "0?X");
  EXPECT_EQ(enc(0, 3), "000");
  EXPECT_EQ(enc(123456, 4), "0N90");
  EXPECT_EQ(enc(5000, 4), "01>8");
  EXPECT_EQ(decode("CB"), 1234u);
  EXPECT_EQ(decode("1Dh"), 5432u);
  EXPECT_EQ(decode("m2@0"), 16'000'000u);
  EXPECT_EQ(decode("0?X"), 1000u);
  EXPECT_EQ(decode("000"), 0u);
}

TEST(ScipEncoding, MaximaAndSaturation) {
  EXPECT_EQ(max_encodable(2), 4095u);
  EXPECT_EQ(max_encodable(3), 262143u);
  EXPECT_EQ(max_encodable(4), 16777215u);
  EXPECT_EQ(enc(4095, 2), "oo");
  EXPECT_EQ(enc(5600, 2), "oo");  // MS cannot carry 5600 mm (A4): saturates
  EXPECT_EQ(decode(enc(5600, 2)), 4095u);
}

TEST(ScipEncoding, RejectsBadInput) {
  EXPECT_FALSE(decode(""));
  EXPECT_FALSE(decode("0p0"));   // 'p' = 0x70 is above 'o'
  EXPECT_FALSE(decode("0/0"));   // '/' = 0x2F is below '0'
  EXPECT_FALSE(decode("000000"));  // too long
}

TEST(ScipEncoding, RoundTripsEveryWidth) {
  std::mt19937 rng(3);
  for (int width = 1; width <= 4; ++width) {
    for (int i = 0; i < 500; ++i) {
      const std::uint32_t v = static_cast<std::uint32_t>(rng()) & max_encodable(width);
      EXPECT_EQ(decode(enc(v, width)), v);
    }
  }
}

TEST(ScipStatus, Classification) {
  EXPECT_EQ(Status::from("00").classify(), StatusClass::kAccepted);
  EXPECT_EQ(Status::from("99").classify(), StatusClass::kDataFollows);
  EXPECT_EQ(Status::from("0E").classify(), StatusClass::kRequestError);
  EXPECT_EQ(Status::from("0G").classify(), StatusClass::kRequestError);
  EXPECT_EQ(Status::from("04").classify(), StatusClass::kParameterError);
  EXPECT_EQ(Status::from("10").classify(), StatusClass::kStateError);
  EXPECT_EQ(Status::from("21").classify(), StatusClass::kStoppedToVerify);
  EXPECT_EQ(Status::from("49").classify(), StatusClass::kStoppedToVerify);
  EXPECT_EQ(Status::from("50").classify(), StatusClass::kHardwareError);
  EXPECT_EQ(Status::from("97").classify(), StatusClass::kHardwareError);
  EXPECT_EQ(Status::from("98").classify(), StatusClass::kResumed);
  EXPECT_EQ(Status::from("E").classify(), StatusClass::kScip11);
  EXPECT_EQ(Status::from("AB").classify(), StatusClass::kUnknown);
  EXPECT_EQ(Status::from("57").number(), 57);
  EXPECT_EQ(Status::from("0E").number(), -1);
  EXPECT_EQ(Status::from("0").text(), "0");
  EXPECT_TRUE(kStatusOk.ok());
  EXPECT_FALSE(Status::from("0").ok());
}

TEST(Urg04lx, Geometry) {
  EXPECT_EQ(kUrg04lxMeasuredSteps, 682);
  EXPECT_EQ(kUrg04lxScanPeriod, std::chrono::milliseconds(100));
  EXPECT_DOUBLE_EQ(urg04lx_step_to_rad(kUrg04lxFrontStep), 0.0);
  EXPECT_NEAR(rad_to_deg(urg04lx_step_to_rad(kUrg04lxFirstMeasuredStep)), -119.53125, 1e-9);
  EXPECT_NEAR(rad_to_deg(urg04lx_step_to_rad(kUrg04lxLastMeasuredStep)), 119.8828125, 1e-9);
}

}  // namespace
}  // namespace eyecontact::scip
