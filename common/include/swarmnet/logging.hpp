#pragma once
// Logger set-up and a rate limiter for warnings about bad input on the wire.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

namespace swarmnet {

/// A named logger writing to stderr, pattern "[time] [name] [level] message". `level` is an
/// spdlog level name (trace, debug, info, warn, error, critical, off); throws on an unknown one.
std::shared_ptr<spdlog::logger> makeLogger(const std::string& name, const std::string& level = "info");

/// Lets a message through at most once per `period`; counts what it held back.
class RateLimiter {
 public:
  explicit RateLimiter(std::chrono::steady_clock::duration period = std::chrono::seconds(1)) : period_(period) {}
  /// True when a message may be logged now; `suppressed` then receives how many were held back since.
  bool allow(std::uint64_t& suppressed);

 private:
  std::chrono::steady_clock::duration period_;
  std::chrono::steady_clock::time_point last_{};
  bool first_ = true;
  std::uint64_t held_ = 0;
};

/// Bad samples from the wire: each is counted, and warned about at most once per second
/// ("dropped a bad sample: <why> (N more since the last warning, M in all)").
class DroppedSamples {
 public:
  explicit DroppedSamples(std::shared_ptr<spdlog::logger> log) : log_(std::move(log)) {}
  void drop(const std::string& why);
  std::uint64_t count() const { return count_; }

 private:
  std::shared_ptr<spdlog::logger> log_;
  RateLimiter limiter_;
  std::uint64_t count_ = 0;
};

} // namespace swarmnet
