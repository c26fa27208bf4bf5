#pragma once
//! \file What `dcm2vol --list` prints about DICOM series: a table or JSON, never patient data.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formats/dicom.h"

namespace formats {

//! One line per series: index, UID, modality, description, slices, dimensions, spacing (mm).
std::string series_table(const std::vector<DicomSeriesInfo>& series);
//! {"series": [{"index", "uid", "modality", "description", "slices", "dimensions", "spacing"}...]}
nlohmann::json series_json(const std::vector<DicomSeriesInfo>& series);

}  // namespace formats
