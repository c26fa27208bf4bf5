#pragma once
//! \file A structure check of DICOM files, run before GDCM reads one. GDCM trusts element lengths:
//! a short file that declares a 4 GB element makes it allocate and zero-fill 4 GB, and a file cut
//! inside an element header or value fails an assertion in Debian's GDCM (SIGABRT, no message).

#include <fstream>
#include <string>

namespace formats::detail {

//! Walks every data element of the DICOM file `path` (preamble and file meta group, then the data
//! set in its transfer syntax: implicit or explicit VR, little or big endian; sequences and items
//! of defined or undefined length, encapsulated pixel data fragments) and checks that each header
//! and value lies within the file and within the item or sequence that holds it. A file without a
//! file meta group (ACR-NEMA) is walked in the encoding its first element shows; a file that walks
//! cleanly only in the other VR encoding (a writer's mistake GDCM tolerates) passes. A deflated data
//! set is inflated (at most 1 GiB, never held whole) and its elements walked the same way. A PixelData
//! value longer than the file is left to the reader's own truncation message, which says how much
//! is missing.
//! \throw core::InputError naming `path` and the byte of the first element that does not fit.
void check_dicom_structure(const std::string& path);
//! The same on `in`, the file `path` already open (in binary mode); leaves its position anywhere.
void check_dicom_structure(std::ifstream& in, const std::string& path);

}  // namespace formats::detail
