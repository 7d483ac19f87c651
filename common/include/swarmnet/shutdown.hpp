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

  /// Ends a callback's registration when it goes: once ~Hook has returned, the callback neither
  /// runs nor is running. Keep it no longer than what the callback touches (an app's run()): a
  /// signal after the app is gone (the launcher's TERM as an agent exits) would otherwise run the
  /// callback on a destroyed app (ThreadSanitizer found it, bench/tsan.sh).
  class Hook {
   public:
    explicit Hook(ShutdownSignal& s) : s_(&s) {}
    Hook(Hook&& o) noexcept : s_(o.s_) { o.s_ = nullptr; }
    Hook(const Hook&) = delete;
    Hook& operator=(const Hook&) = delete;
    Hook& operator=(Hook&&) = delete;
    ~Hook() {
      if (s_ != nullptr) {
        s_->clear();
      }
    }

   private:
    ShutdownSignal* s_;
  };

  /// `callback` runs on the watcher thread at the signal (at once if one came already), until the
  /// returned Hook goes. One callback at a time: a new one replaces the last.
  [[nodiscard]] Hook onSignal(std::function<void(int)> callback);
  bool requested() const { return signal_.load() != 0; }
  int signal() const { return signal_.load(); }

 private:
  void clear();
  void run();
  std::atomic<int> signal_{0};
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::function<void(int)> callback_;
  std::thread thread_;
};

} // namespace swarmnet
