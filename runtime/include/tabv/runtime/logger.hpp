#pragma once
/// Per-component logging to stderr: "[WARN] [12.345678] [/talker]: message". Lines of different
/// components never interleave. The threshold comes from TABV_LOG_LEVEL (debug, info, warn, error;
/// default info).
#include <string>

namespace tabv {

class Clock;

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

class Logger {
 public:
  /// `clock` may be null (then no time stamp is printed); it must outlive the logger.
  Logger(std::string name, const Clock* clock);
  void debug(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));
  void info(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));
  void warn(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));
  void error(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));
  void log(LogLevel level, const std::string& text) const;
  const std::string& name() const { return name_; }
  /// The process-wide threshold (from TABV_LOG_LEVEL at first use).
  static LogLevel threshold();
  static void set_threshold(LogLevel level);
  /// While held, lines are buffered instead of printed. The graph holds output while it loads, so a
  /// graph that fails to load prints only its error; release(true) prints the held lines.
  static void hold();
  static void release(bool print);

 private:
  std::string name_;
  const Clock* clock_;
};

}  // namespace tabv
