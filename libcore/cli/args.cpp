#include "libcore/cli/args.h"

#include <unistd.h>

#include <algorithm>
#include <thread>

#include "libcore/errors.h"

namespace core::cli {

Args::Args(const Spec& spec, std::string provenance)
    : tool_(spec.tool()), provenance_(std::move(provenance)), options_(spec.options()) {}

const std::string& Args::input() const {
  if (all_inputs_.empty()) throw std::logic_error("tool declared no input");
  return all_inputs_.front();
}

const std::string& Args::input(const std::string& name) const {
  const auto it = positionals_.find(name);
  if (it == positionals_.end() || it->second.empty()) throw std::logic_error("no positional " + name);
  return it->second.front();
}

const std::string& Args::output() const {
  if (output_.empty()) throw UsageError("no output given (-o)");
  return output_;
}

bool Args::given(const std::string& name) const {
  option(name);  // a typo in the tool is a logic error, not "not given"
  return std::find(given_.begin(), given_.end(), name) != given_.end();
}

int Args::threads() const {
  if (threads_ > 0) return threads_;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

Progress Args::progress(const std::string& label) const {
  if (is_quiet_) return {};
  if (!wants_progress_ && !isatty(STDERR_FILENO)) return {};
  return stderr_progress(label);
}

const OptionSpec& Args::option(const std::string& name) const {
  for (const auto& o : options_)
    if (o.name == name) return o;
  throw std::logic_error("undeclared option --" + name);
}

}  // namespace core::cli
