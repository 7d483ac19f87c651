#include "browser.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace swarmnet::test {

namespace {

std::string onPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string p = path != nullptr ? path : "";
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = std::min(p.find(':', start), p.size());
    const std::string candidate = p.substr(start, end - start) + "/" + name;
    if (!p.substr(start, end - start).empty() && ::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
    start = end + 1;
  }
  return "";
}

std::string base64Decode(const std::string& in) {
  auto val = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  int bits = 0, acc = 0;
  for (char c : in) {
    const int v = val(c);
    if (v < 0) {
      continue;
    }
    acc = (acc << 6) | v;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xff));
    }
  }
  return out;
}

} // namespace

std::string Browser::find() {
  if (const char* env = std::getenv("SWARMNET_CHROMIUM"); env != nullptr && *env != '\0') {
    return ::access(env, X_OK) == 0 ? env : "";
  }
  for (const char* name : {"chromium", "chromium-browser"}) {
    if (auto p = onPath(name); !p.empty()) {
      return p;
    }
  }
  return "";
}

Browser::Browser(const std::string& chromium, const std::string& profile_dir, int width, int height) {
  std::filesystem::create_directories(profile_dir);
  int in[2], out[2]; // in: we write, the browser reads (its fd 3); out: it writes (its fd 4)
  if (::pipe(in) != 0 || ::pipe(out) != 0) {
    throw std::runtime_error("pipe failed");
  }
  const std::string profile = "--user-data-dir=" + profile_dir;
  const std::string size = "--window-size=" + std::to_string(width) + "," + std::to_string(height);
  std::vector<std::string> args{chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                                "--disable-extensions", "--disable-background-networking", "--disable-sync",
                                "--disable-component-update", "--disable-default-apps", "--mute-audio",
                                "--hide-scrollbars", profile, size, "--remote-debugging-pipe", "about:blank"};
  pid_ = ::fork();
  if (pid_ < 0) {
    throw std::runtime_error("fork failed");
  }
  if (pid_ == 0) {
    ::setpgid(0, 0);
    ::dup2(in[0], 3);
    ::dup2(out[1], 4);
    for (int fd : {in[0], in[1], out[0], out[1]}) {
      if (fd > 4) {
        ::close(fd);
      }
    }
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    std::vector<char*> argv;
    for (auto& a : args) {
      argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    ::execv(chromium.c_str(), argv.data());
    ::_exit(127);
  }
  ::setpgid(pid_, pid_);
  ::close(in[0]);
  ::close(out[1]);
  to_ = in[1];
  from_ = out[0];
}

Browser::~Browser() {
  try {
    call("Browser.close", nlohmann::json::object(), false, 5.0);
  } catch (...) {
  }
  if (to_ >= 0) {
    ::close(to_);
  }
  if (from_ >= 0) {
    ::close(from_);
  }
  // Chromium's helpers are in its process group: wait a moment for the close, then kill the group.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  int status = 0;
  while (::waitpid(pid_, &status, WNOHANG) == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(-pid_, SIGKILL);
  ::waitpid(pid_, &status, WNOHANG);
}

nlohmann::json Browser::call(const std::string& method, const nlohmann::json& params, bool in_tab, double timeout_s) {
  const long id = ++next_id_;
  nlohmann::json m{{"id", id}, {"method", method}, {"params", params}};
  if (in_tab) {
    if (session_.empty()) {
      throw std::runtime_error("Browser: open() a page first");
    }
    m["sessionId"] = session_;
  }
  const std::string text = m.dump() + std::string(1, '\0');
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(to_, text.data() + done, text.size() - done);
    if (n <= 0) {
      throw std::runtime_error("Browser: the browser is gone (write failed)");
    }
    done += static_cast<std::size_t>(n);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    for (std::size_t nul; (nul = pending_.find('\0')) != std::string::npos;) {
      const auto reply = nlohmann::json::parse(pending_.substr(0, nul));
      pending_.erase(0, nul + 1);
      if (reply.value("id", -1L) == id) {
        if (reply.contains("error")) {
          throw std::runtime_error("Browser: " + method + ": " + reply["error"].dump());
        }
        return reply.value("result", nlohmann::json::object());
      }
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      throw std::runtime_error("Browser: no answer to " + method + " within " + std::to_string(timeout_s) + " s");
    }
    pollfd p{from_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left)) > 0) {
      char buf[65536];
      const ssize_t n = ::read(from_, buf, sizeof buf);
      if (n <= 0) {
        throw std::runtime_error("Browser: the browser is gone (read failed)");
      }
      pending_.append(buf, static_cast<std::size_t>(n));
    }
  }
}

void Browser::open(const std::string& url) {
  const auto target = call("Target.createTarget", {{"url", url}}, false, 30.0);
  const auto attached = call("Target.attachToTarget", {{"targetId", target.at("targetId")}, {"flatten", true}}, false, 30.0);
  session_ = attached.at("sessionId").get<std::string>();
}

nlohmann::json Browser::eval(const std::string& expression, double timeout_s) {
  const auto r = call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}}, true, timeout_s);
  if (r.contains("exceptionDetails")) {
    throw std::runtime_error("Browser: " + expression.substr(0, 120) + ": " + r["exceptionDetails"].dump().substr(0, 400));
  }
  return r.at("result").value("value", nlohmann::json());
}

bool Browser::waitFor(const std::string& condition, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    try {
      if (eval("!!(" + condition + ")") == true) {
        return true;
      }
    } catch (const std::exception&) {
      // the page is still loading: its elements may not exist yet
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

void Browser::screenshot(const std::string& path) {
  const auto r = call("Page.captureScreenshot", {{"format", "png"}}, true, 30.0);
  std::ofstream out(path, std::ios::binary);
  out << base64Decode(r.at("data").get<std::string>());
  if (!out) {
    throw std::runtime_error("Browser: cannot write " + path);
  }
}

} // namespace swarmnet::test
