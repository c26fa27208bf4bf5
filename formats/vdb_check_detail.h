#pragma once
//! \file A structure check of OpenVDB streams, run before OpenVDB's reader sees a byte. That reader
//! trusts every size it reads: a string or metadata length is allocated as stated (1.7 GB for a
//! 10 KB file), a chunk's stated size is read into a buffer of the size the tree expects (a heap
//! overflow), and a grid count is reserved before any grid is read. The check walks the stream the
//! way OpenVDB 10 reads it and refuses the first size the file cannot hold.

#include <functional>
#include <string>

namespace formats::detail {

//! The grid types medmesh reads, as an error message names them.
inline const char* const medmesh_grid_types = "medmesh volumes are float, int32, int16, uint16 or uint8";

//! Checks `bytes`, a whole OpenVDB stream (file format 222-224: OpenVDB 2.3 and later), against
//! the layout OpenVDB's io::Stream will read: the header, the file and grid metadata (every string
//! and value within the file; metadata types OpenVDB knows read at their own size), grid
//! descriptors (their offsets within the file), transforms (linear maps only), and the trees of
//! float, int32, int16, uint16 and uint8 grids (the standard 5-4-3 layout): node masks, tiles and children (aligned,
//! unique, in order), and every value chunk (its stated raw, zip or blosc size within the file and
//! equal to what the node holds; a blosc header's sizes agree with the chunk's).
//! `is_registered_metadata` tells which metadata type names OpenVDB reads by their own layout.
//! With `is_decompressed`, every zip or blosc chunk is also decompressed as OpenVDB will (its own
//! functions): OpenVDB throws on a chunk that does not decompress to the node's size, and leaks the
//! node it was reading when that happens inside a root child (for files another program wrote; a
//! medmesh file's content hash already vouches for its chunks).
//! Delayed-load metadata (written by openvdb::io::File, used only to seek) is renamed in place to a
//! type OpenVDB does not know, so that it is skipped by its stated size instead of parsed.
//! \throw core::InputError naming `name` and the byte where the stream stops making sense.
void check_vdb_stream(std::string& bytes, const std::string& name, bool is_decompressed,
                      const std::function<bool(const std::string&)>& is_registered_metadata);

}  // namespace formats::detail
