#pragma once
//! \file The parsed command line a tool's run() receives.

#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "libcore/cli/progress.h"
#include "libcore/cli/spec.h"

namespace core::cli {

class Args {
 public:
  Args(const Spec& spec, std::string provenance);

  //! The first positional input.
  const std::string& input() const;
  //! A positional input by name (a variadic one gives its first value).
  const std::string& input(const std::string& name) const;
  //! Every value of the variadic positional (or of all positionals when there is none).
  const std::vector<std::string>& inputs() const { return all_inputs_; }

  //! The -o value. \throw UsageError when the tool declared it optional and it is absent
  const std::string& output() const;
  bool has_output() const { return !output_.empty(); }

  template <class T>
  T get(const std::string& name) const {
    const Value& value = option(name).value;
    if (const T* typed = std::get_if<T>(&value)) return *typed;
    throw std::logic_error("option --" + name + " read with the wrong type");
  }
  bool flag(const std::string& name) const { return get<bool>(name); }
  std::vector<std::string> list(const std::string& name) const { return get<std::vector<std::string>>(name); }
  //! Whether the user set the option on the command line.
  bool given(const std::string& name) const;
  //! The tool's own options as the user gave them, in command-line order: one (name, value) pair per
  //! value, repeats included (a flag gives "true"), for tools whose options are steps applied in the
  //! order given (volseg). The common options (-o, -q, --json, --threads...) and positionals are left out.
  const std::vector<std::pair<std::string, std::string>>& ordered_options() const { return ordered_; }

  const std::string& tool() const { return tool_; }
  //! "medmesh X.Y.Z: TOOL ARGS..." for writers to embed.
  const std::string& provenance() const { return provenance_; }
  bool json() const { return is_json_; }
  bool quiet() const { return is_quiet_; }
  bool verbose() const { return is_verbose_; }
  //! --threads, 0 resolved to the number of cores.
  int threads() const;
  //! A progress bar for a step, active only when stderr is a TTY or --progress was given, and not -q.
  Progress progress(const std::string& label) const;

 private:
  friend class Parser;
  const OptionSpec& option(const std::string& name) const;

  std::string tool_;
  std::string provenance_;
  std::vector<OptionSpec> options_;
  std::map<std::string, std::vector<std::string>> positionals_;
  std::vector<std::string> positional_order_;
  std::vector<std::string> all_inputs_;
  std::vector<std::string> given_;
  std::vector<std::pair<std::string, std::string>> ordered_;
  std::string output_;
  bool is_json_ = false, is_quiet_ = false, is_verbose_ = false, wants_progress_ = false;
  int threads_ = 0;
};

}  // namespace core::cli
