#include "swarmnet/view/view_state.hpp"

namespace swarmnet::view {

std::string ViewState::documentText() {
  std::lock_guard<std::mutex> lock(mutex_);
  return view_.hasMission() ? view_.document().dump() : std::string("null");
}

std::optional<std::string> ViewState::deltaText(Cursor& c) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto d = view_.delta(c);
  if (d.is_null()) {
    return std::nullopt;
  }
  return d.dump();
}

} // namespace swarmnet::view
