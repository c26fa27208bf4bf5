#include "libcore/cli/report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace core::cli {
namespace {

void render_text(const nlohmann::json& value, const std::string& indent, std::ostringstream& out) {
  for (auto it = value.begin(); it != value.end(); ++it) {
    out << indent << it.key() << ":";
    if (it->is_object()) {
      out << "\n";
      render_text(*it, indent + "  ", out);
    } else if (it->is_number_float()) {
      out << " " << format_number(it->get<double>()) << "\n";
    } else if (it->is_string()) {
      out << " " << it->get<std::string>() << "\n";
    } else {
      out << " " << it->dump() << "\n";
    }
  }
}

}  // namespace

std::string format_number(double value, int digits) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string Report::render(bool as_json) const {
  if (as_json) return json_.dump() + "\n";
  if (has_data_) return data_;
  if (has_text_) return text_;
  std::ostringstream out;
  render_text(json_, "", out);
  return out.str();
}

}  // namespace core::cli
