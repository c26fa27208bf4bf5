#pragma once
//! \file A QualityReport as the tetquality tool prints it: JSON (CONTRACT.md), text with TetGen-style
//! histograms, and CSV rows for tables.

#include <nlohmann/json.hpp>
#include <string>

#include "libcore/tetmesh/tet_quality.h"

namespace core {

//! The contract's object: points, tets, min_dihedral, max_dihedral, alpha, beta, aspect_ratio,
//! radius_edge, volume (with total), dihedral/face_angle/aspect_ratio histograms, inverted, degenerate.
//! Open histogram edges (infinity) become null.
nlohmann::json quality_to_json(const QualityReport& report);

//! A readable report: a table of min/mean/max per measure and the three histograms laid out as
//! TetGen's -V statistics.
std::string quality_to_text(const QualityReport& report, const std::string& name);

//! "mesh,points,tets,min_dihedral_min,...,inverted,degenerate" (no newline).
std::string quality_csv_header();
//! One row matching quality_csv_header(); `name` is quoted when it needs to be.
std::string quality_csv_row(const QualityReport& report, const std::string& name);

}  // namespace core
