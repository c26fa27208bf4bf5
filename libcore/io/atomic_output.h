#pragma once
//! \file Output files that appear whole or not at all.
//!
//! Data goes to a temporary file in the target's folder (same file system, so the final rename is
//! atomic) and is renamed over the target only on commit(). A failure before commit, an exception or
//! a crash leaves the previous file of that name untouched and removes the temporary one; so does
//! SIGINT, SIGTERM or SIGHUP (a handler removes the temporary files, then the signal ends the process).
//! The path "-" means stdout; binary data is refused when stdout is a terminal.

#include <fstream>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace core::io {

class AtomicOutput {
 public:
  //! \param is_binary refuse "-" when stdout is a terminal
  //! \throw OutputError if the temporary file cannot be created
  explicit AtomicOutput(std::string path, bool is_binary = false);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  std::ostream& stream();
  const std::string& path() const { return path_; }
  bool is_stdout() const { return path_ == "-"; }

  //! Flushes, checks every write succeeded, and renames the temporary file to the target.
  //! \throw OutputError naming the target if anything failed
  void commit();

 private:
  void discard() noexcept;

  std::string path_;
  std::string temp_path_;
  std::ofstream file_;
  bool is_committed_ = false;
  int slot_ = -1;  //!< where the signal handler finds temp_path_
};

//! Several outputs of one run (e.g. OUT.node, OUT.ele, OUT.vtk) committed together at the end, so a
//! failure while writing any of them leaves none of them behind.
class OutputSet {
 public:
  AtomicOutput& add(const std::string& path, bool is_binary = false);
  void commit_all();

 private:
  std::vector<std::unique_ptr<AtomicOutput>> outputs_;
};

//! True when `path` is "-" and stdout is a terminal (binary data must not go there).
bool is_terminal_stdout(const std::string& path);

}  // namespace core::io
