// Numbers in deck columns: Nastran's 8- and 16-column reals and the 20 characters CalculiX reads.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "formats/deck_text_detail.h"
#include "formats/nastran.h"

namespace {

using formats::detail::RealStyle;

// Nastran's "1.5-5" as C's "1.5e-5": an exponent sign after the first character.
double read_nastran(const std::string& text) {
  std::string c = text;
  const auto sign = c.find_first_of("+-", 1);
  if (sign != std::string::npos) c.insert(sign, "e");
  return std::strtod(c.c_str(), nullptr);
}

std::string nastran(double value, int width, bool& is_exact) { return formats::nastran_real(value, width, is_exact); }

TEST(NastranReal, HandPickedValues) {
  bool is_exact = false;
  EXPECT_EQ(nastran(0.25, 8, is_exact), ".25");
  EXPECT_TRUE(is_exact);
  EXPECT_EQ(nastran(-0.125, 8, is_exact), "-.125");
  EXPECT_EQ(nastran(1.5e-5, 8, is_exact), "1.5-5");
  EXPECT_EQ(nastran(2e30, 8, is_exact), "2.+30");
  EXPECT_EQ(nastran(3, 8, is_exact), "3.");
  EXPECT_EQ(nastran(0, 8, is_exact), "0.");
  EXPECT_EQ(nastran(100000, 8, is_exact), "100000.");
  EXPECT_TRUE(is_exact);
  // 17 significant digits fit neither field: 16 columns keep the most digits that fit, and say so.
  EXPECT_EQ(nastran(259.25739070799523, 16, is_exact), "259.257390707995");
  EXPECT_FALSE(is_exact);
  // Below 1 fixed notation keeps two digits more than the exponent form ("3.333333333333-1"), as
  // long as the zeros after the point are fewer than the exponent's columns.
  EXPECT_EQ(nastran(1.0 / 3.0, 16, is_exact), ".333333333333333");
  EXPECT_FALSE(is_exact);
  EXPECT_EQ(nastran(1.0 / 3.0, 8, is_exact), ".3333333");
  EXPECT_EQ(nastran(-1.0 / 3.0, 8, is_exact), "-.333333");
  EXPECT_EQ(nastran(0.25925739070799517, 16, is_exact), ".259257390707995");
  EXPECT_EQ(nastran(0.025925739070799517, 16, is_exact), ".025925739070800");
  EXPECT_EQ(nastran(0.0025925739070799517, 16, is_exact), "2.592573907080-3");  // a tie: the exponent form
  EXPECT_EQ(nastran(0.99999999999999989, 16, is_exact), "1.00000000000000");
  EXPECT_EQ(nastran(-1.0 / 3.0 * 1e-20, 8, is_exact), "-3.33-21");
  EXPECT_FALSE(is_exact);
  // Exact texts stay the shortest.
  EXPECT_EQ(nastran(0.0001234, 8, is_exact), ".0001234");
  EXPECT_TRUE(is_exact);
}

// Metre coordinates of a mesh (0.001 to 1 m, full doubles): 16 columns keep 15 significant digits
// down to 0.1 m, 14 down to 0.01 m, 13 below (the exponent form's share), counted independently
// of the writer's own search from the value's decade.
TEST(NastranReal, BelowOneKeepsTheDigitsFixedNotationHolds) {
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> exponent(-3, 0);
  for (int i = 0; i < 20000; ++i) {
    const double value = std::pow(10.0, exponent(random)) * (i % 2 ? 1 : -1);
    if (std::abs(value) >= 0.99) continue;  // rounding up to 1 adds a digit before the point
    bool is_exact = true;
    const std::string text = nastran(value, 16, is_exact);
    if (is_exact) continue;
    const int decade = static_cast<int>(std::floor(std::log10(std::abs(value))));  // -1, -2 or -3
    const int sign = value < 0 ? 1 : 0;
    const int fixed_digits = 16 - sign - 1 + (decade + 1);  // ".0d...": the point and the zeros
    const int exponent_digits = 16 - sign - 1 - 2;          // "d.ddd-1": the point and the exponent
    const int best = std::max(fixed_digits, exponent_digits);
    const double back = read_nastran(text);
    EXPECT_LE(std::abs(back - value), std::abs(value) * 0.5 * std::pow(10.0, 1 - best) * (1 + 1e-9))
        << value << " -> " << text;
  }
}

// For random doubles of every magnitude: the text fits; it reads back exactly whenever the shortest
// exact digits fit; otherwise it is as close as its digits allow.
TEST(NastranReal, FitsAndIsExactWhenItCanBe) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> mantissa(-10, 10);
  std::uniform_int_distribution<int> exponent(-40, 40), digits(1, 17);
  int exact = 0, rounded = 0;
  for (int i = 0; i < 20000; ++i) {
    // Values with few digits (common in meshes of voxel grids) and full doubles.
    double value = mantissa(random) * std::pow(10.0, exponent(random));
    const double scale = std::pow(10.0, digits(random));
    if (i % 2 == 0) value = std::round(value / std::pow(10.0, std::floor(std::log10(std::abs(value)))) * scale) / scale;
    for (const int width : {8, 16}) {
      bool is_exact = false;
      const std::string text = nastran(value, width, is_exact);
      ASSERT_LE(static_cast<int>(text.size()), width) << value;
      ASSERT_NE(text.find('.'), std::string::npos) << text;
      const double back = read_nastran(text);
      if (is_exact) {
        ++exact;
        EXPECT_EQ(back, value) << text;
      } else {
        ++rounded;
        // Not exact only when C's shortest round-trip digits, in any layout, need more columns.
        char shortest[40];
        const auto end = std::to_chars(shortest, shortest + sizeof shortest, value, std::chars_format::scientific).ptr;
        const auto mantissa_digits = static_cast<int>(std::string(shortest, end).find('e')) - (value < 0) - 1;
        EXPECT_GT(mantissa_digits + 1 + (value < 0), width - 3) << value << " -> " << text;
        // Rounded to its digits: within half a unit of the last one kept.
        int kept = 0;
        bool is_leading = true;
        for (std::size_t k = 0; k < text.size() && !(k > 0 && (text[k] == '+' || text[k] == '-')); ++k) {
          if (text[k] < '0' || text[k] > '9') continue;
          if (is_leading && text[k] == '0') continue;
          is_leading = false;
          ++kept;
        }
        EXPECT_GE(kept, width - 8) << value << " -> " << text;
        EXPECT_LE(std::abs(back - value), std::abs(value) * 0.5 * std::pow(10.0, 1 - kept) * (1 + 1e-9))
            << value << " -> " << text;
      }
    }
  }
  EXPECT_GT(exact, 1000);
  EXPECT_GT(rounded, 1000);
}

TEST(CalculixReal, TwentyColumnsHoldEveryDoubleOfAMeshExactly) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> coordinate(-1000, 1000);
  for (int i = 0; i < 20000; ++i) {
    const double value = coordinate(random);
    bool is_exact = false;
    const std::string text = formats::detail::real_text(value, 20, RealStyle::c, is_exact);
    ASSERT_TRUE(is_exact) << value << " -> " << text;
    ASSERT_LE(text.size(), 20u);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), value) << text;
  }
  bool is_exact = true;
  EXPECT_EQ(formats::detail::real_text(-1.2345678901234567e-100, 20, RealStyle::c, is_exact), "-1.234567890123e-100");
  EXPECT_FALSE(is_exact);
}

}  // namespace
