#pragma once
//! \file The mean edge length of a triangle surface: the scale that steps and caps on it are set by.

#include "libcore/surface/surface_mesh.h"

namespace core {

//! \brief Mean length of the triangles' edges in mm, each shared edge counted once per triangle;
//!   0 for a surface without triangles.
//! \pre Indices are valid.
double mean_edge_length(const SurfaceMesh& mesh);

}  // namespace core
