#pragma once
//! \file Internal to the .vdb writer: a volume still held in a core::LeafStore written as OpenVDB's
//! io::Stream writes the grid the store becomes, without building that grid. OpenVDB writes the
//! whole tree's structure (every node's masks) before any leaf's values, in the tree's order, which
//! is not the order slices arrive in; so the store is built one 128^3 node at a time, three times:
//! for the grid's statistics, for its structure, and for its values. OpenVDB's own code writes each
//! node; this file writes only the root and the top-level nodes' headers. It includes OpenVDB.

#include <openvdb/openvdb.h>

#include <ostream>

#include "libcore/volume/leaf_store.h"

namespace formats::detail {

//! Whether write_stored_volume writes `store`: every store but one where a whole 4096^3 top-level
//! node is one value (OpenVDB makes it a root tile; the caller then builds the grid).
bool is_streamable(const core::LeafStore& store);

//! Writes the bytes `openvdb::io::Stream(os).write({grid})` gives for the grid `store` becomes, named
//! and described by `metadata`, with the transform of the store's geometry (UUID as OpenVDB makes it).
//! \pre is_streamable(store)
void write_stored_volume(const core::LeafStore& store, const openvdb::MetaMap& metadata, std::ostream& os);

}  // namespace formats::detail
