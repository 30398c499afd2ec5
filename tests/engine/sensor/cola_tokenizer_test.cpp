#include "sensor/cola_tokenizer.h"

#include <gtest/gtest.h>

namespace lidarmap::sensor::cola {
namespace {

TEST(ColaTokenizer, HexAndSignedDecimalNumbers) {
  EXPECT_EQ(*parseNumber("1388"), 5000);
  EXPECT_EQ(*parseNumber("21D"), 541);
  EXPECT_EQ(*parseNumber("ff"), 255);
  EXPECT_EQ(*parseNumber("+2500"), 2500);
  EXPECT_EQ(*parseNumber("-450000"), -450000);
  EXPECT_EQ(*parseNumber("FFFFFFFF"), 0xFFFFFFFFll);
  EXPECT_FALSE(parseNumber("12G4").ok());
  EXPECT_FALSE(parseNumber("+").ok());
  EXPECT_FALSE(parseNumber("+12a").ok());
  EXPECT_FALSE(parseNumber("123456789").ok());  // more than 32 bits of hex
  EXPECT_FALSE(parseNumber("").ok());
}

TEST(ColaTokenizer, TwosComplementAngles) {
  Tokenizer t("FFF92230 225510 -450000 +2250000");
  EXPECT_EQ(*t.i32("a"), -450000);
  EXPECT_EQ(*t.i32("b"), 2250000);
  EXPECT_EQ(*t.i32("c"), -450000);
  EXPECT_EQ(*t.i32("d"), 2250000);
  EXPECT_TRUE(t.atEnd());
}

TEST(ColaTokenizer, HexFloat) {
  Tokenizer t("3F800000 00000000 40490FDB");
  EXPECT_FLOAT_EQ(*t.hexFloat("scale"), 1.0f);
  EXPECT_FLOAT_EQ(*t.hexFloat("offset"), 0.0f);
  EXPECT_NEAR(*t.hexFloat("pi"), 3.14159265f, 1e-6);
  EXPECT_EQ(hexFloat(1.0f), "3F800000");
}

TEST(ColaTokenizer, LengthPrefixedStringsMayContainSpaces) {
  Tokenizer t("10 LMS10x_FieldEval 10 V1.36-21.10.2010 B not defined 0 7");
  EXPECT_EQ(*t.lengthString("name"), "LMS10x_FieldEval");
  EXPECT_EQ(*t.lengthString("version"), "V1.36-21.10.2010");
  EXPECT_EQ(*t.lengthString("location"), "not defined");
  EXPECT_EQ(*t.lengthString("empty"), "");
  EXPECT_EQ(*t.integer("after"), 7);
  EXPECT_TRUE(t.atEnd());
}

TEST(ColaTokenizer, StringRunningPastTheEndIsAnError) {
  Tokenizer t("20 short");
  auto s = t.lengthString("device name");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("device name"), std::string::npos);
  EXPECT_NE(s.error().find("past the end"), std::string::npos);
}

TEST(ColaTokenizer, MissingFieldNamesTheField) {
  Tokenizer t("1");
  EXPECT_TRUE(t.integer("first").ok());
  auto v = t.integer("scan counter");
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error(), "missing field scan counter");
}

TEST(ColaTokenizer, RangeChecked) {
  Tokenizer t("65");  // 0x65 = 101
  auto v = t.integer("number of scans", 2, 100);
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.error().find("101"), std::string::npos);
}

TEST(ColaTokenizer, DoubleSpaceIsAnEmptyField) {
  Tokenizer t("1  2");
  EXPECT_TRUE(t.integer("a").ok());
  EXPECT_FALSE(t.integer("b").ok());
}

TEST(ColaTokenizer, EncodersRoundTrip) {
  EXPECT_EQ(hex(5000), "1388");
  EXPECT_EQ(hex(0), "0");
  EXPECT_EQ(hexI32(-450000), "FFF92230");
  EXPECT_EQ(signedDecimal(2500), "+2500");
  EXPECT_EQ(signedDecimal(-450000), "-450000");
  EXPECT_EQ(lengthString("not defined"), "B not defined");
  EXPECT_EQ(lengthString(""), "0");
  for (int32_t v : {-450000, 0, 1, 2250000, INT32_MIN, INT32_MAX}) {
    const std::string hs = hexI32(v), ds = signedDecimal(v);  // the tokenizer views, not owns
    Tokenizer a(hs), b(ds);
    EXPECT_EQ(*a.i32("hex"), v);
    EXPECT_EQ(*b.i32("dec"), v);
  }
}

}  // namespace
}  // namespace lidarmap::sensor::cola
