#include "libcore/cli/progress.h"

#include <algorithm>
#include <cstdio>

namespace core::cli {

Progress stderr_progress(const std::string& label) {
  struct State {
    std::string label;
    int last_percent = -1;
  };
  auto state = std::make_shared<State>(State{label, -1});
  return Progress([state](double fraction) {
    const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0);
    if (percent == state->last_percent) return;
    state->last_percent = percent;
    constexpr int width = 30;
    const int filled = percent * width / 100;
    std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%", state->label.c_str(), filled,
                 "==============================", width - filled, "", percent);
    if (percent == 100) std::fputc('\n', stderr);
    std::fflush(stderr);
  });
}

}  // namespace core::cli
