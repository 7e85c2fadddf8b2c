#include "grancal/core/log.hpp"

#include <atomic>
#include <cstdio>

namespace grancal::log {
namespace {
std::atomic<Level> g_level{Level::info};
}

void set_level(Level l) { g_level = l; }
Level level() { return g_level; }

void write(Level l, std::string_view message) {
  const char* tag = l == Level::warn ? "warning: " : (l == Level::error ? "error: " : "");
  std::fprintf(stderr, "%s%.*s\n", tag, static_cast<int>(message.size()), message.data());
}

}  // namespace grancal::log
