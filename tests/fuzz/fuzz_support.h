#pragma once
//! \file Shared by the libFuzzer targets of tests/fuzz: a private sandbox
//! folder for the readers that take file names, and the one rule every target
//! applies: a reader may refuse its input only with a core::Error (the tools
//! turn it into one error line and an exit code). Any other exception, a crash,
//! a leak or a sanitizer report is a finding.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "libcore/errors.h"

namespace fuzz {

//! A folder of this process' own (under TMPDIR, else /dev/shm, else /tmp),
//! made on first use and removed at exit. Detached headers name their data
//! files relative to it.
const std::string& sandbox();

//! Writes `bytes` to sandbox()/name (replacing it) and returns its path.
std::string write_file(const std::string& name, std::string_view bytes);

//! Removes every file of the sandbox (files only: the readers make no folders).
void clear_sandbox();

//! A fuzz input that holds several files: "#FILE NAME\n" starts each one (NAME:
//! letters, digits,
//! '.', '_' and '-', at most 40 characters, not starting with '.'). Bytes
//! before the first marker belong to a file named `default_name`, so that a
//! plain file is an input too.
struct InputFile {
  std::string name;
  std::string_view bytes;
};
std::vector<InputFile> split_files(std::string_view input, const std::string& default_name);

//! Writes every file of `input` (split_files) into the sandbox, removes the
//! files an earlier input left there that this one does not have, and returns
//! the path of the first one.
std::string write_files(std::string_view input, const std::string& default_name);

//! The input as text.
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

//! Volume readers are given this voxel limit, so that a lying header costs
//! megabytes, not gigabytes (the limit itself is what the tools' --max-voxels
//! tests check).
constexpr std::size_t max_voxels = std::size_t(1) << 22;

//! Runs `read`; a core::Error is the expected refusal of a bad input.
//! True when MEDMESH_FUZZ_VERBOSE is set: refusals are printed (to see what seeds reach).
bool is_verbose();

//! Runs `read`; a core::Error is the expected refusal of a bad input.
template <class Read>
void expect_read_or_refusal(Read&& read) {
  try {
    read();
  } catch (const core::Error& error) {
    if (is_verbose()) std::fprintf(stderr, "refused: %s\n", error.message().c_str());
  }
}

}  // namespace fuzz
