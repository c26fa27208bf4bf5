#include "formats/header_text.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "libcore/errors.h"

namespace formats::detail {

std::vector<HeaderLine> read_header_lines(const std::string& path, bool stops_at_blank,
                                          bool (*is_last)(const std::string& line), std::uint64_t& data_offset) {
  constexpr std::size_t max_line = std::size_t(1) << 16, max_header = std::size_t(1) << 20;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError(std::string("cannot open file: ") + std::strerror(errno), {path});
  std::vector<HeaderLine> lines;
  std::uint64_t offset = 0;
  std::string text;
  for (std::int64_t number = 1;; ++number) {
    text.clear();
    char c = 0;
    bool has_end = false;
    while (in.get(c)) {
      ++offset;
      if (c == '\n') {
        has_end = true;
        break;
      }
      if (text.size() >= max_line)
        throw core::ParseError("line longer than 64 KiB: not a text header", core::Location::at_line(path, number));
      text += c;
    }
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (offset > max_header) throw core::ParseError("header longer than 1 MiB", core::Location::at_line(path, number));
    if (stops_at_blank && text.empty() && has_end) break;
    if (!has_end && text.empty()) break;  // end of file
    lines.push_back({text, number});
    if (is_last && is_last(text)) break;
    if (!has_end) break;
  }
  data_offset = offset;
  return lines;
}

bool parse_numbers(const std::string& text, std::vector<double>& numbers) {
  numbers.clear();
  std::string token;
  auto flush = [&]() -> bool {
    if (token.empty()) return true;
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(token.c_str(), &end);
    token.clear();
    if (*end != '\0' || errno == ERANGE || !std::isfinite(value)) return false;
    numbers.push_back(value);
    return true;
  };
  for (char c : text) {
    if (c == ' ' || c == '\t' || c == ',' || c == '(' || c == ')') {
      if (!flush()) return false;
    } else {
      token += c;
    }
  }
  return flush();
}

bool parse_count(const std::string& text, std::uint64_t& value) {
  const std::string t = trim(text);
  if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos || t.size() > 19) return false;
  value = std::strtoull(t.c_str(), nullptr, 10);
  return true;
}

bool parse_integer(const std::string& text, std::int64_t& value) {
  const std::string t = trim(text);
  const bool is_negative = !t.empty() && t[0] == '-';
  std::uint64_t magnitude = 0;
  if (!parse_count(is_negative ? t.substr(1) : t, magnitude)) return false;
  value = is_negative ? -static_cast<std::int64_t>(magnitude) : static_cast<std::int64_t>(magnitude);
  return true;
}

}  // namespace formats::detail
