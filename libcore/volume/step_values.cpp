#include "libcore/volume/step_values.h"

#include <charconv>
#include <cmath>

#include "libcore/errors.h"

namespace core {

namespace {

[[noreturn]] void refuse(const std::string& text, const std::string& option, const std::string& what) {
  throw UsageError(option + " wants " + what + ", got '" + text + "'");
}

}  // namespace

int parse_whole(const std::string& text, const std::string& option, const std::string& what) {
  int value = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || stop != end) refuse(text, option, what);
  return value;
}

double parse_decimal(const std::string& text, const std::string& option, const std::string& what) {
  double value = 0;
  const char* end = text.data() + text.size();
  const char* begin = text.data() + (!text.empty() && text[0] == '+' ? 1 : 0);  // from_chars refuses '+'
  const auto [stop, error] = std::from_chars(begin, end, value);
  if (text.empty() || error != std::errc() || stop != end || !std::isfinite(value)) refuse(text, option, what);
  return value;
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    parts.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return parts;
    start = comma + 1;
  }
}

}  // namespace core
