#pragma once
//! \file What a volume holds in memory now (Volume::memory_bytes is the figure of its grid, which a
//! volume from VolumeBuilder only builds when one is asked for).

#include <cstddef>

#include "libcore/volume/volume.h"

namespace core {

//! Bytes `volume` holds: its block store's (values, block index, tiles, fills) while no grid is
//! built, else the grid's (memory_bytes).
std::size_t held_bytes(const Volume& volume);

}  // namespace core
