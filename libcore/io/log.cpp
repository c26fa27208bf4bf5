#include "libcore/io/log.h"

#include <cstdio>
#include <mutex>

namespace core::log {
namespace {
std::string g_tool = "medmesh";
Level g_level = Level::normal;
std::mutex g_mutex;

void emit(const char* kind, const std::string& message) {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::fprintf(stderr, "%s: %s%s\n", g_tool.c_str(), kind, message.c_str());
}
}  // namespace

void set_tool(const std::string& tool) { g_tool = tool; }
const std::string& tool() { return g_tool; }
void set_level(Level level) { g_level = level; }
Level level() { return g_level; }

void warn(const std::string& message) {
  if (g_level >= Level::normal) emit("warning: ", message);
}
void info(const std::string& message) {
  if (g_level >= Level::normal) emit("", message);
}
void detail(const std::string& message) {
  if (g_level >= Level::verbose) emit("", message);
}

}  // namespace core::log
