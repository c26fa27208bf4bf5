#include "formats/dicom_list.h"

#include <algorithm>
#include <cstdio>

namespace formats {
namespace {

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

}  // namespace

std::string series_table(const std::vector<DicomSeriesInfo>& series) {
  std::vector<std::vector<std::string>> rows = {
      {"index", "uid", "modality", "description", "slices", "dimensions", "spacing"}};
  for (const auto& s : series)
    rows.push_back({std::to_string(s.index), s.uid, s.modality, s.description, std::to_string(s.slices),
                    std::to_string(s.size[0]) + "x" + std::to_string(s.size[1]) + "x" + std::to_string(s.size[2]),
                    number(s.spacing[0]) + "x" + number(s.spacing[1]) + "x" + number(s.spacing[2])});
  std::vector<std::size_t> widths(rows.front().size(), 0);
  for (const auto& row : rows)
    for (std::size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  std::string text;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      line += row[c];
      if (c + 1 < row.size()) line += std::string(widths[c] - row[c].size() + 2, ' ');
    }
    text += line + "\n";
  }
  return text;
}

nlohmann::json series_json(const std::vector<DicomSeriesInfo>& series) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : series)
    list.push_back({{"index", s.index},
                    {"uid", s.uid},
                    {"modality", s.modality},
                    {"description", s.description},
                    {"slices", s.slices},
                    {"dimensions", s.size},
                    {"spacing", s.spacing}});
  return {{"series", list}};
}

}  // namespace formats
