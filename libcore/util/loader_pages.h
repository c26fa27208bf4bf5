#pragma once
//! \file Giving back the pages the dynamic loader touched at start-up and no longer needs.
//!
//! Binding a large C++ library reads its dynamic string and symbol tables: every relocation looks up
//! a symbol by name, so nearly all of them become resident. libopenvdb's string table alone is 22 MB
//! of mangled template names, resident in every process that links it, for the whole run, though
//! nothing reads it again once binding is done (all our objects bind at load: BIND_NOW). The pages
//! are clean file pages: dropping them from the process costs nothing, and a later look-up (dlsym, a
//! dlopen resolving against them) faults them back in from the page cache.

#include <cstddef>

namespace core {

//! Drops the resident pages of every loaded object's read-only segment holding its dynamic string
//! table (headers, hash, symbol and string tables, relocation records), when that segment holds no
//! code and no writable data. Returns the bytes of address space released (0 where unsupported).
//! Linux only; a no-op elsewhere. Thread-safe; cheap (one pass over the loaded objects).
std::size_t release_loader_pages();

}  // namespace core
