#pragma once
// The page's files (view/web/), built into swarm-view (view/CMakeLists.txt), so that the page works
// offline and the binary needs no install tree.
#include <string_view>

namespace swarmnet::view {

struct Asset {
  std::string_view path; ///< e.g. "/view.js"
  const char* type;      ///< Content-Type
  std::string_view body;
};

/// The asset served at `path`, or nullptr.
const Asset* findAsset(std::string_view path);

} // namespace swarmnet::view
