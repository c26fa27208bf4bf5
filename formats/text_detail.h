#pragma once
//! \file Internal to formats/: the small text helpers every text reader needs (ASCII case folding,
//! trimming), once.

#include <string>
#include <string_view>

namespace formats::detail {

//! `text` without the blanks (space, tab, CR, LF) at its ends.
inline std::string_view trim_view(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

inline std::string trim(const std::string& text) { return std::string(trim_view(text)); }

//! ASCII letters folded; other bytes (UTF-8 included) kept, whatever the locale.
inline std::string lowercase(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

inline std::string uppercase(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return out;
}

}  // namespace formats::detail
