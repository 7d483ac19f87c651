#pragma once
// SIGINT/SIGTERM to a shutdown trigger without a global: the signals are blocked in every thread
// and one watcher thread takes them with sigtimedwait, then runs the registered callback (which
// sets a DDS guard condition, waking the main loop's waitset, as Cyclone's pong example does).
#include <atomic>
#include <functional>
#include <mutex>
#include <thread>

namespace swarmnet {

class ShutdownSignal {
 public:
  /// Blocks SIGINT and SIGTERM. Construct it in main before any other thread (DDS too) starts.
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  /// `callback` runs on the watcher thread at the signal (at once if one came already).
  void onSignal(std::function<void(int)> callback);
  bool requested() const { return signal_.load() != 0; }
  int signal() const { return signal_.load(); }

 private:
  void run();
  std::atomic<int> signal_{0};
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::function<void(int)> callback_;
  std::thread thread_;
};

} // namespace swarmnet
