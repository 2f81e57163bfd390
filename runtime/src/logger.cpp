#include "tabv/runtime/logger.hpp"

#include <atomic>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "tabv/runtime/clock.hpp"

namespace tabv {

namespace {
std::mutex& output_mutex() {
  static std::mutex m;
  return m;
}

LogLevel level_from_env() {
  const char* env = std::getenv("TABV_LOG_LEVEL");
  if (env == nullptr) return LogLevel::kInfo;
  if (std::strcmp(env, "debug") == 0) return LogLevel::kDebug;
  if (std::strcmp(env, "warn") == 0) return LogLevel::kWarn;
  if (std::strcmp(env, "error") == 0) return LogLevel::kError;
  return LogLevel::kInfo;
}

bool g_held = false;                      // guarded by output_mutex()
std::vector<std::string>& held_lines() {  // guarded by output_mutex()
  static std::vector<std::string> lines;
  return lines;
}

std::atomic<int>& threshold_storage() {
  static std::atomic<int> t{static_cast<int>(level_from_env())};
  return t;
}

const char* level_name(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return "DEBUG";
    case LogLevel::kInfo:
      return "INFO";
    case LogLevel::kWarn:
      return "WARN";
    case LogLevel::kError:
      return "ERROR";
  }
  return "?";
}
}  // namespace

Logger::Logger(std::string name, const Clock* clock) : name_(std::move(name)), clock_(clock) {}

LogLevel Logger::threshold() { return static_cast<LogLevel>(threshold_storage().load()); }
void Logger::set_threshold(LogLevel level) { threshold_storage().store(static_cast<int>(level)); }

void Logger::hold() {
  std::lock_guard<std::mutex> lock(output_mutex());
  g_held = true;
}

void Logger::release(bool print) {
  std::lock_guard<std::mutex> lock(output_mutex());
  g_held = false;
  if (print) {
    for (const auto& l : held_lines()) std::fputs(l.c_str(), stderr);
    std::fflush(stderr);
  }
  held_lines().clear();
}

void Logger::log(LogLevel level, const std::string& text) const {
  if (static_cast<int>(level) < threshold_storage().load()) return;
  char line[1400];
  if (clock_ != nullptr) {
    std::snprintf(line, sizeof line, "[%s] [%.6f] [%s]: %s\n", level_name(level), clock_->now_s(), name_.c_str(),
                  text.c_str());
  } else {
    std::snprintf(line, sizeof line, "[%s] [%s]: %s\n", level_name(level), name_.c_str(), text.c_str());
  }
  std::lock_guard<std::mutex> lock(output_mutex());
  if (g_held) {
    held_lines().emplace_back(line);
    return;
  }
  std::fputs(line, stderr);
  std::fflush(stderr);
}

#define TABV_LOGGER_FORMAT(level)                                   \
  if (static_cast<int>(level) < threshold_storage().load()) return; \
  char buffer[1024];                                                \
  va_list args;                                                     \
  va_start(args, fmt);                                              \
  std::vsnprintf(buffer, sizeof buffer, fmt, args);                 \
  va_end(args);                                                     \
  log(level, buffer)

void Logger::debug(const char* fmt, ...) const { TABV_LOGGER_FORMAT(LogLevel::kDebug); }
void Logger::info(const char* fmt, ...) const { TABV_LOGGER_FORMAT(LogLevel::kInfo); }
void Logger::warn(const char* fmt, ...) const { TABV_LOGGER_FORMAT(LogLevel::kWarn); }
void Logger::error(const char* fmt, ...) const { TABV_LOGGER_FORMAT(LogLevel::kError); }

#undef TABV_LOGGER_FORMAT

}  // namespace tabv
