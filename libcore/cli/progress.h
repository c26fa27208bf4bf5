#pragma once
//! \file Progress of a long step, reported as a fraction in [0, 1].
//! A default-constructed Progress does nothing, so library functions take one by value with `= {}`.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

namespace core {

class Progress {
 public:
  Progress() = default;
  explicit Progress(std::function<void(double)> report) : report_(std::move(report)) {}

  void operator()(double fraction) const {
    if (report_) report_(fraction);
  }
  void update(std::size_t done, std::size_t total) const {
    if (report_) report_(total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total));
  }
  bool is_active() const { return static_cast<bool>(report_); }

 private:
  std::function<void(double)> report_;
};

namespace cli {
//! A progress bar on stderr ("LABEL [=====     ]  50%"), redrawn at most every 1% step, ended with a
//! newline when the fraction reaches 1.
Progress stderr_progress(const std::string& label);
}  // namespace cli

}  // namespace core
