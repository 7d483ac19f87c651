#pragma once
// The view's model shared between the thread that feeds it (DDS, or the replay loader) and the
// HTTP server's thread: a RunView behind a mutex, and the JSON texts the server sends.
#include "swarmnet/view/run_view.hpp"

#include <functional>
#include <mutex>
#include <optional>
#include <string>

namespace swarmnet::view {

class ViewState {
 public:
  explicit ViewState(RunView view) : view_(std::move(view)) {}
  /// Runs f(RunView&) under the lock.
  template <typename F>
  auto update(F&& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    return f(view_);
  }
  /// The whole document as JSON text ("null" before a mission).
  std::string documentText();
  /// The next stream message for a client at `c` (advancing it), or nullopt when it is up to date.
  std::optional<std::string> deltaText(Cursor& c);

 private:
  std::mutex mutex_;
  RunView view_;
};

} // namespace swarmnet::view
