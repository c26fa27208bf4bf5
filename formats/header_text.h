#pragma once
//! \file Internal to the text-header readers of formats/ (MetaImage, NRRD): the header's lines with
//! their numbers and where the header ends, and strict number parsing.

#include <cstdint>
#include <string>
#include <vector>

#include "formats/text_detail.h"

namespace formats::detail {

struct HeaderLine {
  std::string text;       //!< without the line end ("\n" or "\r\n")
  std::int64_t line = 0;  //!< 1-based
};

//! Reads lines from the start of `path` until `is_last(line)` is true (inclusive) or, when
//! `stops_at_blank`, until an empty line (exclusive, consumed). `data_offset` receives the byte after
//! the last line read. \throw core::InputError when the file cannot be opened; core::ParseError when a
//! line is longer than 64 KiB or the header exceeds 1 MiB (not a text header)
std::vector<HeaderLine> read_header_lines(const std::string& path, bool stops_at_blank,
                                          bool (*is_last)(const std::string& line), std::uint64_t& data_offset);

//! Every number of `text`, separated by white space, commas or parentheses. False when a token is
//! not a finite number.
bool parse_numbers(const std::string& text, std::vector<double>& numbers);
//! A whole non-negative integer (no sign, no fraction, no trailing text).
bool parse_count(const std::string& text, std::uint64_t& value);
//! A whole integer, optionally negative.
bool parse_integer(const std::string& text, std::int64_t& value);

}  // namespace formats::detail
