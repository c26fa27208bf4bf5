#pragma once
//! \file A tool's declared interface: positional inputs, -o, options with defaults and checks.
//! The shared layer (tool_main.h) turns it into a CLI11 parser and adds the common options of
//! CONTRACT.md: -h/--help, --version, -q, -v, --json, --progress, --threads.

#include <string>
#include <variant>
#include <vector>

namespace core::cli {

//! A check on an option's value, shown in --help and enforced at parse time (exit 1).
struct Validator {
  enum class Kind { none, at_least, in_range, one_of } kind = Kind::none;
  double low = 0, high = 0;
  std::vector<std::string> choices;
};
inline Validator at_least(double low) { return {Validator::Kind::at_least, low, 0, {}}; }
inline Validator in_range(double low, double high) { return {Validator::Kind::in_range, low, high, {}}; }
inline Validator one_of(std::vector<std::string> choices) {
  return {Validator::Kind::one_of, 0, 0, std::move(choices)};
}

using Value = std::variant<bool, int, double, std::string, std::vector<std::string>>;

struct OptionSpec {
  std::string name;  //!< long name without dashes
  std::string help;
  Value value;       //!< the default, replaced by the parsed value
  Validator check;
  bool is_flag = false;
  bool is_list = false;      //!< repeatable, collects every occurrence
  bool is_required = false;
  bool has_default = true;   //!< false: "not given" is a state of its own (see Args::given)
};

struct PositionalSpec {
  std::string name;
  std::string help;
  bool is_variadic = false;  //!< takes one or more values; only the last positional may be
};

class Spec {
 public:
  Spec(std::string tool, std::string summary) : tool_(std::move(tool)), summary_(std::move(summary)) {}

  //! A required positional input.
  Spec& input(std::string name, std::string help);
  //! One or more positional inputs (must come last).
  Spec& inputs(std::string name, std::string help);
  //! Required -o/--output.
  Spec& output(std::string help);
  //! -o/--output that may be omitted.
  Spec& optional_output(std::string help);

  Spec& option(std::string name, int default_value, std::string help, Validator check = {});
  Spec& option(std::string name, double default_value, std::string help, Validator check = {});
  Spec& option(std::string name, std::string default_value, std::string help, Validator check = {});
  Spec& option(std::string name, const char* default_value, std::string help, Validator check = {});
  //! A string option without default: Args::given() tells whether the user set it.
  Spec& optional(std::string name, std::string help, Validator check = {});
  //! A repeatable string option.
  Spec& list(std::string name, std::string help);
  Spec& flag(std::string name, std::string help);
  Spec& example(std::string command_line);

  const std::string& tool() const { return tool_; }
  const std::string& summary() const { return summary_; }
  const std::vector<PositionalSpec>& positionals() const { return positionals_; }
  const std::vector<OptionSpec>& options() const { return options_; }
  const std::vector<std::string>& examples() const { return examples_; }
  bool has_output() const { return output_ != Output::none; }
  bool is_output_required() const { return output_ == Output::required; }
  const std::string& output_help() const { return output_help_; }

 private:
  Spec& add(OptionSpec option);

  std::string tool_, summary_;
  std::vector<PositionalSpec> positionals_;
  std::vector<OptionSpec> options_;
  std::vector<std::string> examples_;
  enum class Output { none, required, optional } output_ = Output::none;
  std::string output_help_;
};

}  // namespace core::cli
