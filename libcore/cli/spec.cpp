#include "libcore/cli/spec.h"

#include <stdexcept>

namespace core::cli {

Spec& Spec::input(std::string name, std::string help) {
  if (!positionals_.empty() && positionals_.back().is_variadic)
    throw std::logic_error("a positional after a variadic one");
  positionals_.push_back({std::move(name), std::move(help), false});
  return *this;
}

Spec& Spec::inputs(std::string name, std::string help) {
  if (!positionals_.empty() && positionals_.back().is_variadic)
    throw std::logic_error("two variadic positionals");
  positionals_.push_back({std::move(name), std::move(help), true});
  return *this;
}

Spec& Spec::output(std::string help) {
  output_ = Output::required;
  output_help_ = std::move(help);
  return *this;
}

Spec& Spec::optional_output(std::string help) {
  output_ = Output::optional;
  output_help_ = std::move(help);
  return *this;
}

Spec& Spec::add(OptionSpec option) {
  for (const auto& existing : options_)
    if (existing.name == option.name) throw std::logic_error("option declared twice: " + option.name);
  options_.push_back(std::move(option));
  return *this;
}

Spec& Spec::option(std::string name, int default_value, std::string help, Validator check) {
  return add({std::move(name), std::move(help), default_value, std::move(check)});
}
Spec& Spec::option(std::string name, double default_value, std::string help, Validator check) {
  return add({std::move(name), std::move(help), default_value, std::move(check)});
}
Spec& Spec::option(std::string name, std::string default_value, std::string help, Validator check) {
  return add({std::move(name), std::move(help), std::move(default_value), std::move(check)});
}
Spec& Spec::option(std::string name, const char* default_value, std::string help, Validator check) {
  return option(std::move(name), std::string(default_value), std::move(help), std::move(check));
}
Spec& Spec::optional(std::string name, std::string help, Validator check) {
  OptionSpec option{std::move(name), std::move(help), std::string(), std::move(check)};
  option.has_default = false;
  return add(std::move(option));
}
Spec& Spec::list(std::string name, std::string help) {
  OptionSpec option{std::move(name), std::move(help), std::vector<std::string>(), {}};
  option.is_list = true;
  option.has_default = false;
  return add(std::move(option));
}
Spec& Spec::flag(std::string name, std::string help) {
  OptionSpec option{std::move(name), std::move(help), false, {}};
  option.is_flag = true;
  return add(std::move(option));
}
Spec& Spec::example(std::string command_line) {
  examples_.push_back(std::move(command_line));
  return *this;
}

}  // namespace core::cli
