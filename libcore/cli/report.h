#pragma once
//! \file A tool's report: one JSON object (--json) or readable text, on stdout.

#include <nlohmann/json.hpp>
#include <string>

namespace core::cli {

class Report {
 public:
  //! Adds a value to the JSON report; nested objects via json().
  template <class T>
  void add(const std::string& key, T&& value) {
    json_[key] = std::forward<T>(value);
  }
  nlohmann::json& json() { return json_; }
  const nlohmann::json& json() const { return json_; }

  //! Readable text that replaces the default rendering (one "key: value" line per entry).
  void set_text(std::string text) { text_ = std::move(text); has_text_ = true; }
  //! Replaces the readable report by data (e.g. CSV) that goes to stdout even without --json.
  void set_data(std::string data) { data_ = std::move(data); has_data_ = true; }

  bool has_data() const { return has_data_; }

  //! What goes to stdout: the JSON object, the data, or the readable text.
  std::string render(bool as_json) const;

 private:
  nlohmann::json json_ = nlohmann::json::object();
  std::string text_, data_;
  bool has_text_ = false, has_data_ = false;
};

//! `value` printed with `digits` significant digits, shortest form ("0.5", "1.414", "1e-07").
std::string format_number(double value, int digits = 6);

}  // namespace core::cli
