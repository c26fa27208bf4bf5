#pragma once
//! \file Warnings and detail for the user, on stderr, prefixed with the tool's name.
//! Library code reports through these instead of printing; `-q` and `-v` set the level.

#include <string>

namespace core::log {

enum class Level { quiet = 0, normal = 1, verbose = 2 };

void set_tool(const std::string& tool);
//! The name set_tool() gave ("medmesh" before), for messages written outside this module.
const std::string& tool();
void set_level(Level level);
Level level();

//! "TOOL: warning: MESSAGE", unless quiet.
void warn(const std::string& message);
//! "TOOL: MESSAGE", unless quiet.
void info(const std::string& message);
//! "TOOL: MESSAGE", only with -v.
void detail(const std::string& message);

}  // namespace core::log
