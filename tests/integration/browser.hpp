#pragma once
// A real browser for the tests: headless Chromium driven over the DevTools protocol on a pipe
// (--remote-debugging-pipe: JSON messages, NUL-terminated, on file descriptors 3 and 4), so a test
// can load a page, evaluate JavaScript in it and take screenshots. Each Browser has a profile
// folder of its own.
#include <nlohmann/json.hpp>

#include <string>

namespace swarmnet::test {

class Browser {
 public:
  /// Chromium's path: $SWARMNET_CHROMIUM, else chromium or chromium-browser on PATH; "" when none.
  static std::string find();

  /// Starts `chromium` headless with a fresh profile in `profile_dir`, a window of width x height.
  Browser(const std::string& chromium, const std::string& profile_dir, int width = 1400, int height = 900);
  ~Browser();
  Browser(const Browser&) = delete;
  Browser& operator=(const Browser&) = delete;

  /// Opens `url` in a new tab, which later calls act on.
  void open(const std::string& url);
  /// The value of a JavaScript expression in the tab (returned by value). Throws on an exception in
  /// the page or when the browser does not answer within `timeout_s`.
  nlohmann::json eval(const std::string& expression, double timeout_s = 10.0);
  /// Evaluates `condition` until it is true (every 50 ms) for up to `timeout_s`; true if it became so.
  bool waitFor(const std::string& condition, double timeout_s);
  /// A PNG of the tab's viewport.
  void screenshot(const std::string& path);

 private:
  nlohmann::json call(const std::string& method, const nlohmann::json& params, bool in_tab, double timeout_s = 10.0);
  int pid_ = -1;
  int to_ = -1;   // our end of the browser's fd 3
  int from_ = -1; // our end of the browser's fd 4
  long next_id_ = 0;
  std::string session_;
  std::string pending_;
};

} // namespace swarmnet::test
