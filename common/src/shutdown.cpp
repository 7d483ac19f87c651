#include "swarmnet/shutdown.hpp"

#include <csignal>
#include <ctime>
#include <pthread.h>

namespace swarmnet {

namespace {
sigset_t shutdownSet() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}
} // namespace

ShutdownSignal::ShutdownSignal() {
  const sigset_t set = shutdownSet();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  thread_ = std::thread([this] { run(); });
}

ShutdownSignal::~ShutdownSignal() {
  stop_ = true;
  if (thread_.joinable()) {
    thread_.join();
  }
}

ShutdownSignal::Hook ShutdownSignal::onSignal(std::function<void(int)> callback) {
  std::lock_guard<std::mutex> lock(mutex_);
  callback_ = std::move(callback);
  if (signal_.load() != 0 && callback_) {
    callback_(signal_.load());
  }
  return Hook(*this);
}

void ShutdownSignal::clear() {
  std::lock_guard<std::mutex> lock(mutex_); // a callback running now ends first
  callback_ = nullptr;
}

void ShutdownSignal::run() {
  const sigset_t set = shutdownSet();
  const timespec timeout{0, 100 * 1000 * 1000};
  while (!stop_.load()) {
    siginfo_t info;
    const int sig = sigtimedwait(&set, &info, &timeout);
    if (sig > 0) {
      signal_ = sig;
      std::lock_guard<std::mutex> lock(mutex_);
      if (callback_) {
        callback_(sig);
      }
    }
  }
}

} // namespace swarmnet
