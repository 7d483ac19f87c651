#include "swarmnet/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <stdexcept>

namespace swarmnet {

std::shared_ptr<spdlog::logger> makeLogger(const std::string& name, const std::string& level) {
  auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off") {
    throw std::invalid_argument("unknown log level '" + level + "' (trace, debug, info, warn, error, critical, off)");
  }
  auto logger = spdlog::get(name);
  if (!logger) {
    logger = spdlog::stderr_color_mt(name);
  }
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(lvl);
  return logger;
}

bool RateLimiter::allow(std::uint64_t& suppressed) {
  const auto now = std::chrono::steady_clock::now();
  if (first_ || now - last_ >= period_) {
    first_ = false;
    last_ = now;
    suppressed = held_;
    held_ = 0;
    return true;
  }
  ++held_;
  return false;
}

void DroppedSamples::drop(const std::string& why) {
  ++count_;
  std::uint64_t held = 0;
  if (limiter_.allow(held)) {
    log_->warn("dropped a bad sample: {} ({} more since the last warning, {} in all)", why, held, count_);
  }
}

} // namespace swarmnet
