#pragma once
// swarm-view's web server (Boost.Beast, one thread): the page and its files, the run as JSON
// (GET /api/run) and, live, a stream of deltas as server-sent events (GET /api/events), one message
// per client as fast as that client reads (at most kMaxStreamRate a second): a slow client gets
// the newest frame, not a backlog, and a client that reads nothing for io_timeout is closed.
//
// Refused without harm: methods other than GET and HEAD (405), unknown paths (404), request
// headers over header_limit bytes (431), a request body over 1 KiB (413), malformed requests (400), more than
// max_clients connections (503), a request not complete within io_timeout (closed).
#include "swarmnet/view/view_state.hpp"

#include <spdlog/logger.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace swarmnet::view {

struct ServerOptions {
  std::string bind = "127.0.0.1";       ///< address to listen on (loopback unless told otherwise)
  std::uint16_t port = 8080;            ///< 0: any free port (port() tells which)
  std::size_t max_clients = 64;         ///< connections at once
  std::chrono::milliseconds io_timeout{10000}; ///< a request must arrive, a write complete, within this
  std::size_t header_limit = 8192;      ///< [bytes] of a request's header
  bool live = true;                     ///< false (replay): no /api/events
};

/// [messages/s] the stream sends one client at most.
inline constexpr double kMaxStreamRate = 30.0;

class HttpServer {
 public:
  /// Binds and listens (throws std::runtime_error naming the address on failure).
  HttpServer(const ServerOptions& options, ViewState& state, std::shared_ptr<spdlog::logger> log);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// The port it listens on.
  std::uint16_t port() const;
  /// Serves on the calling thread until stop().
  void run();
  /// From any thread: stop serving (run() returns).
  void stop();
  /// From any thread: the model changed; streams send what their clients lack.
  void notify();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace swarmnet::view
