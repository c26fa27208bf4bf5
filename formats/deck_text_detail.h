#pragma once
//! \file Fast text output for the deck writers: numbers formatted with
//! std::to_chars into a buffer that is handed to the stream in large blocks (a
//! deck of millions of elements is mostly numbers).

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "libcore/io/log.h"
#include "libcore/util/parallel_tasks.h"

namespace formats::detail {

//! How a real is spelt: C's "1.5e-05", or Nastran's "1.5-5" (a decimal point always present).
enum class RealStyle { c, nastran };

//! `value` in at most `width` characters: the shortest text that reads back exactly when one fits,
//! else the most precise that fits ("0.25" may become ".25" to save a column).
//! \param[out] is_exact whether the text reads back to exactly `value`
std::string real_text(double value, int width, RealStyle style, bool& is_exact);

//! Room for any text real_text_into() writes.
inline constexpr int kRealTextRoom = 48;

//! real_text() without allocating (a deck holds millions of numbers): writes the text into `out`
//! (kRealTextRoom chars) and returns its size.
int real_text_into(double value, int width, RealStyle style, char* out, bool& is_exact);

//! A real's shortest exact texts, in %g and in scientific form (made compact; -1 when too long),
//! computed once for the several widths a writer tries.
struct ShortestReal {
  char general[kRealTextRoom];
  int general_size = -1;
  char scientific[kRealTextRoom];
  int scientific_size = -1;
};
void shortest_real(double value, RealStyle style, ShortestReal& out);
//! The shortest exact text of at most `width` characters into `out`, or -1 when none fits.
int exact_real_into(const ShortestReal& shortest, int width, char* out);
//! real_text_into() given the value's shortest texts (shortest_real).
int real_text_into(double value, const ShortestReal& shortest, int width, RealStyle style, char* out, bool& is_exact);

class DeckText {
 public:
  explicit DeckText(std::ostream& out) : out_(&out) { buffer_.reserve(kBlock + 256); }
  //! A piece of a deck (write_pieces): text kept in memory until the deck takes it.
  DeckText() = default;
  ~DeckText() { flush(); }
  DeckText(const DeckText&) = delete;
  DeckText& operator=(const DeckText&) = delete;

  DeckText& operator<<(std::string_view text) {
    buffer_.append(text);
    maybe_flush();
    return *this;
  }
  DeckText& operator<<(char c) {
    buffer_.push_back(c);
    maybe_flush();
    return *this;
  }
  //! An integer in decimal.
  DeckText& integer(long long value) {
    char digits[24];
    const auto end = std::to_chars(digits, digits + sizeof digits, value).ptr;
    buffer_.append(digits, end);
    maybe_flush();
    return *this;
  }
  //! The shortest decimal that reads back to the same double ("0.1", "1e-05",
  //! "123456789").
  DeckText& real(double value) {
    char digits[32];
    const auto end = std::to_chars(digits, digits + sizeof digits, value).ptr;
    buffer_.append(digits, end);
    maybe_flush();
    return *this;
  }
  //! As real(), in at most `width` characters (real_text); counts the values that had to be rounded.
  DeckText& real_within(double value, int width) {
    char text[kRealTextRoom];
    bool is_exact = true;
    buffer_.append(text, static_cast<std::size_t>(real_text_into(value, width, RealStyle::c, text, is_exact)));
    if (!is_exact) ++rounded_;
    maybe_flush();
    return *this;
  }
  //! `n` blanks.
  DeckText& blanks(int n) {
    if (n > 0) buffer_.append(static_cast<std::size_t>(n), ' ');
    maybe_flush();
    return *this;
  }
  //! Values real_within() could not write exactly, and those count_rounded() was told of.
  std::size_t rounded() const { return rounded_; }
  //! Counts `n` more values that had to be rounded (a writer formatting its own fields).
  void count_rounded(std::size_t n) { rounded_ += n; }
  //! As real(), with a decimal point always present ("1." rather than "1",
  //! "1.e-05"), for readers that take a number without one for an integer.
  DeckText& real_with_point(double value) {
    char digits[40];
    const auto end = std::to_chars(digits, digits + sizeof digits, value).ptr;
    const std::string_view text(digits, static_cast<std::size_t>(end - digits));
    if (text.find_first_of(".naif") != std::string_view::npos) {
      buffer_.append(text);
    } else if (const auto e = text.find('e'); e != std::string_view::npos) {
      buffer_.append(text.substr(0, e)).append(".").append(text.substr(e));
    } else {
      buffer_.append(text).append(".");
    }
    maybe_flush();
    return *this;
  }
  void flush() {
    if (!out_) return;
    out_->write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }
  //! Appends a piece's text (and its rounded values) and empties the piece.
  void take(DeckText& piece) {
    flush();
    if (out_) {
      out_->write(piece.buffer_.data(), static_cast<std::streamsize>(piece.buffer_.size()));
    } else {
      buffer_.append(piece.buffer_);
    }
    rounded_ += piece.rounded_;
    piece.buffer_.clear();
    piece.rounded_ = 0;
  }

 private:
  static constexpr std::size_t kBlock = std::size_t{1} << 20;
  void maybe_flush() {
    if (out_ && buffer_.size() >= kBlock) flush();
  }
  std::ostream* out_ = nullptr;
  std::string buffer_;
  std::size_t rounded_ = 0;
};

//! \brief Text made in `n` pieces side by side and appended to `text` in their order: piece i is
//!   make(i, piece), `piece` a DeckText of its own. The bytes do not depend on `threads`; pieces
//!   are made at most 2 * threads at a time, so memory holds those pieces, never the deck.
//! \throw what make throws (the lowest piece's error, as for one thread)
template <class Make>
void write_pieces(DeckText& text, std::size_t n, int threads, Make&& make) {
  const std::size_t window = 2 * core::parallel_task_workers(n, threads);
  std::vector<DeckText> pieces(window);
  for (std::size_t first = 0; first < n; first += window) {
    const std::size_t count = std::min(window, n - first);
    core::parallel_tasks(count, threads, [&](std::size_t i, std::size_t) { make(first + i, pieces[i]); });
    for (std::size_t i = 0; i < count; ++i) text.take(pieces[i]);
  }
}

//! Writes `count` integers from `next()` (each plus `offset`) as
//! comma-separated lines of `per_line`.
template <class Next>
void integer_lines(DeckText& text, std::size_t count, int per_line, long long offset, Next next) {
  for (std::size_t i = 0; i < count; ++i) {
    text.integer(static_cast<long long>(next(i)) + offset);
    text << ((i + 1) % static_cast<std::size_t>(per_line) == 0 || i + 1 == count ? "\n" : ", ");
  }
}

//! Says that `count` values of the deck `path` did not fit `limit` ("Nastran's 16 columns") exactly
//! and were rounded (nothing when there were none), and counts them in `*counted` for the report.
inline void warn_rounded(std::size_t count, std::string_view limit, const std::string& path, std::size_t* counted) {
  if (counted) *counted += count;
  if (count > 0)
    core::log::warn(std::to_string(count) + " values need more than " + std::string(limit) +
                    " and were rounded to the digits that fit (" + path + ")");
}

//! Provenance text as comment lines with `prefix` ("** ", "$ ", "! ").
inline void comment_lines(DeckText& text, std::string_view prefix, std::string_view lines) {
  std::size_t start = 0;
  while (start <= lines.size()) {
    const auto end = lines.find('\n', start);
    const auto line = lines.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    text << prefix << line << '\n';
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
}

namespace real_detail {

// compact() into `out` (room for text.size() + 1 chars), without allocating; returns the size.
inline int compact_into(std::string_view text, RealStyle style, char* out) {
  const auto e = text.find('e');
  std::string_view mantissa = text.substr(0, e);
  int n = 0;
  if (mantissa.size() > 2 && mantissa[0] == '0' && mantissa[1] == '.') {
    mantissa.remove_prefix(1);
  } else if (mantissa.size() > 3 && mantissa[0] == '-' && mantissa[1] == '0' && mantissa[2] == '.') {
    out[n++] = '-';
    mantissa.remove_prefix(2);
  }
  for (const char c : mantissa) out[n++] = c;
  if (style == RealStyle::nastran && mantissa.find('.') == std::string_view::npos) out[n++] = '.';
  if (e != std::string_view::npos) {
    if (style != RealStyle::nastran) out[n++] = 'e';
    out[n++] = text[e + 1];
    std::string_view digits = text.substr(e + 2);
    while (digits.size() > 1 && digits[0] == '0') digits.remove_prefix(1);
    for (const char c : digits) out[n++] = c;
  }
  return n;
}

// to_chars' text of `value` in `format` (with `precision` digits, or the shortest when < 0) made
// compact into `out`; -1 when to_chars has no room (a fixed text of a huge value: it fits no field).
inline int formatted_into(double value, std::chars_format format, int precision, RealStyle style, char* out) {
  char digits[kRealTextRoom - 8];
  const auto [end, error] = precision < 0 ? std::to_chars(digits, digits + sizeof digits, value, format)
                                          : std::to_chars(digits, digits + sizeof digits, value, format, precision);
  if (error != std::errc()) return -1;
  return compact_into(std::string_view(digits, static_cast<std::size_t>(end - digits)), style, out);
}

}  // namespace real_detail

inline void shortest_real(double value, RealStyle style, ShortestReal& out) {
  out.general_size = real_detail::formatted_into(value, std::chars_format::general, -1, style, out.general);
  out.scientific_size = real_detail::formatted_into(value, std::chars_format::scientific, -1, style, out.scientific);
}

inline int exact_real_into(const ShortestReal& shortest, int width, char* out) {
  // The shortest digits in C's %g form, else in scientific form: the first that fits.
  for (const auto& [text, size] : {std::pair<const char*, int>{shortest.general, shortest.general_size},
                                   {shortest.scientific, shortest.scientific_size}})
    if (size >= 0 && size <= width) {
      std::memcpy(out, text, static_cast<std::size_t>(size));
      return size;
    }
  return -1;
}

inline int real_text_into(double value, const ShortestReal& shortest, int width, RealStyle style, char* out,
                          bool& is_exact) {
  using real_detail::formatted_into;
  is_exact = true;
  if (const int size = exact_real_into(shortest, width, out); size >= 0) return size;
  const auto fits = [width](int size) { return size >= 0 && size <= width; };
  // The shortest exact digits do not fit, so no text of `width` characters is exact: the one with
  // the most digits that fits. Precisions start from an estimate of what fits and go down.
  is_exact = false;
  const int sign = value < 0 ? 1 : 0;
  int best = -1, best_digits = 0;
  const int scientific_start = width - sign - 2 - (style == RealStyle::nastran ? 3 : 4);
  for (int p = std::max(0, scientific_start + 1); p >= 0; --p) {
    if (const int size = formatted_into(value, std::chars_format::scientific, p, style, out); fits(size)) {
      best = size;
      best_digits = p + 1;
      break;
    }
  }
  // Fixed notation keeps more digits than scientific when the exponent is small: "259.257390707995"
  // or, below 1, ".333333333333333" (its leading zeros after the point are not digits kept).
  const double magnitude = std::abs(value);
  if (magnitude > 0 && std::isfinite(magnitude)) {
    const int integer_digits = static_cast<int>(std::floor(std::log10(magnitude))) + 1;  // <= 0 below 1
    char fixed[kRealTextRoom];
    for (int p = std::max(0, width - sign - 1 - std::max(integer_digits, 0) + 1); p >= 0; --p) {
      if (const int size = formatted_into(value, std::chars_format::fixed, p, style, fixed); fits(size)) {
        if (integer_digits + p > best_digits) best = size, std::memcpy(out, fixed, static_cast<std::size_t>(size));
        break;
      }
    }
  }
  return best >= 0 ? best : formatted_into(value, std::chars_format::scientific, 0, style, out);
}

inline int real_text_into(double value, int width, RealStyle style, char* out, bool& is_exact) {
  ShortestReal shortest;
  shortest_real(value, style, shortest);
  return real_text_into(value, shortest, width, style, out, is_exact);
}

inline std::string real_text(double value, int width, RealStyle style, bool& is_exact) {
  char text[kRealTextRoom];
  const int size = real_text_into(value, width, style, text, is_exact);
  return std::string(text, static_cast<std::size_t>(std::max(size, 0)));
}

}  // namespace formats::detail
