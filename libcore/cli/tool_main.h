#pragma once
//! \file The main() every tool shares: parse, run, report, exit code.
//!
//! Exit codes (CONTRACT.md): 0 success, 1 usage, 2 bad input, 3 processing failed, 4 output failed.
//! Every failure prints exactly one line "TOOL: error: WHAT (WHERE)" on stderr.

#include "libcore/cli/args.h"
#include "libcore/cli/report.h"
#include "libcore/cli/spec.h"

namespace core::cli {

using SpecFunction = Spec (*)();
using RunFunction = void (*)(const Args&, Report&);

int tool_main(int argc, char** argv, SpecFunction spec, RunFunction run);

//! "medmesh X.Y.Z: ARGV..." with arguments shell-quoted where needed.
std::string provenance_of(int argc, char** argv);

}  // namespace core::cli

#define CORE_TOOL_MAIN(spec_function, run_function) \
  int main(int argc, char** argv) { return core::cli::tool_main(argc, argv, spec_function, run_function); }
