#include "swarmnet/view/http_server.hpp"

#include "swarmnet/view/web_assets.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <spdlog/spdlog.h>

#include <list>
#include <stdexcept>

namespace swarmnet::view {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

/// Headers every answer carries: nothing cached, nothing loaded from elsewhere.
template <typename Response>
void commonHeaders(Response& res) {
  res.set(http::field::server, "swarm-view");
  res.set(http::field::cache_control, "no-store");
  res.set("X-Content-Type-Options", "nosniff");
  res.set("Content-Security-Policy",
          "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; connect-src 'self'");
}

http::response<http::string_body> plain(http::status status, unsigned version, const std::string& text) {
  http::response<http::string_body> res{status, version};
  commonHeaders(res);
  res.set(http::field::content_type, "text/plain; charset=utf-8");
  res.body() = text + "\n";
  res.prepare_payload();
  return res;
}

} // namespace

struct HttpServer::Impl {
  ServerOptions opt;
  ViewState& state;
  std::shared_ptr<spdlog::logger> log;
  asio::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::size_t clients = 0;
  struct Stream;
  std::list<std::weak_ptr<Stream>> streams;

  Impl(const ServerOptions& o, ViewState& s, std::shared_ptr<spdlog::logger> l) : opt(o), state(s), log(std::move(l)) {}

  // ---- one connection: requests, one after the other (keep-alive) ----
  struct Session : std::enable_shared_from_this<Session> {
    Impl& srv;
    beast::tcp_stream stream;
    beast::flat_buffer buffer;
    std::optional<http::request_parser<http::string_body>> parser;
    std::shared_ptr<void> answer; // the response being written

    Session(Impl& s, tcp::socket socket) : srv(s), stream(std::move(socket)) { ++srv.clients; }
    ~Session() { --srv.clients; }

    void start() { read(); }

    void read() {
      parser.emplace();
      parser->header_limit(static_cast<std::uint32_t>(srv.opt.header_limit));
      parser->body_limit(1024); // none is needed: a small one is read (and its method refused), a larger one refused
      stream.expires_after(srv.opt.io_timeout);
      http::async_read(stream, buffer, *parser, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onRead(ec); });
    }

    void onRead(beast::error_code ec) {
      if (ec == http::error::end_of_stream || ec == beast::error::timeout || ec == asio::error::operation_aborted ||
          ec == asio::error::connection_reset || ec == asio::error::eof) {
        return close();
      }
      if (ec == http::error::header_limit) {
        return refuse(plain(http::status::request_header_fields_too_large, 11, "request header too large"));
      }
      if (ec == http::error::body_limit) {
        return refuse(plain(http::status::payload_too_large, 11, "a request body is not accepted here"));
      }
      if (ec) {
        return refuse(plain(http::status::bad_request, 11, "bad request: " + ec.message()));
      }
      handle(parser->release());
    }

    void handle(http::request<http::string_body>&& req) {
      const unsigned v = req.version();
      if (req.method() != http::verb::get && req.method() != http::verb::head) {
        auto res = plain(http::status::method_not_allowed, v, "only GET and HEAD");
        res.set(http::field::allow, "GET, HEAD");
        return send(std::move(res), req.keep_alive());
      }
      std::string path(req.target());
      if (const auto q = path.find('?'); q != std::string::npos) {
        path.resize(q);
      }
      if (path == "/api/events") {
        if (!srv.opt.live) {
          return send(plain(http::status::not_found, v, "a replay has no live stream: GET /api/run"), req.keep_alive());
        }
        return toStream(req.method() == http::verb::head);
      }
      http::response<http::string_body> res{http::status::ok, v};
      commonHeaders(res);
      if (path == "/api/run") {
        res.set(http::field::content_type, "application/json");
        res.body() = srv.state.documentText();
      } else if (const Asset* a = findAsset(path == "/" ? "/index.html" : path)) {
        res.set(http::field::content_type, a->type);
        res.body().assign(a->body.data(), a->body.size());
      } else {
        return send(plain(http::status::not_found, v, "no such page: " + path.substr(0, 200)), req.keep_alive());
      }
      res.keep_alive(req.keep_alive());
      res.prepare_payload();
      if (req.method() == http::verb::head) {
        res.body().clear(); // prepare_payload set the length of the body a GET gets
      }
      send(std::move(res), req.keep_alive());
    }

    void send(http::response<http::string_body>&& res, bool keep_alive) {
      res.keep_alive(keep_alive);
      auto sp = std::make_shared<http::response<http::string_body>>(std::move(res));
      answer = sp;
      stream.expires_after(srv.opt.io_timeout);
      http::async_write(stream, *sp, [self = shared_from_this(), keep_alive](beast::error_code ec, std::size_t) {
        self->answer.reset();
        if (ec || !keep_alive) {
          return self->close();
        }
        self->read();
      });
    }

    /// An answer after which the connection closes (what is left of the request is not read).
    void refuse(http::response<http::string_body>&& res) {
      srv.log->warn("refused a request: {} {}", res.result_int(), res.body().substr(0, res.body().size() - 1));
      send(std::move(res), false);
    }

    void close() {
      beast::error_code ignored;
      stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
      stream.socket().close(ignored);
    }

    void toStream(bool head_only);
  };

  // ---- a live stream: server-sent events ----
  struct Stream : std::enable_shared_from_this<Stream> {
    Impl& srv;
    tcp::socket socket;
    asio::steady_timer timer;       // the next send (rate limit, keep-alive)
    asio::steady_timer write_timer; // a write that does not complete in io_timeout: the client is gone
    Cursor cursor;
    std::string out; // the message being written
    bool writing = false, closed = false;
    Clock::time_point last_send{};
    Clock::time_point last_write{Clock::now()};
    char sink[512];
    std::string peer;

    Stream(Impl& s, tcp::socket&& so) : srv(s), socket(std::move(so)), timer(s.ioc), write_timer(s.ioc) {
      ++srv.clients;
      beast::error_code ec;
      const auto ep = socket.remote_endpoint(ec);
      peer = ec ? std::string("a client") : ep.address().to_string() + ":" + std::to_string(ep.port());
    }
    ~Stream() { --srv.clients; }

    void start() {
      out = "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n"
            "X-Content-Type-Options: nosniff\r\nConnection: keep-alive\r\n\r\nretry: 1000\n\n";
      write();
      watchClient();
    }

    /// Anything the client sends (it should send nothing) or its close ends the stream.
    void watchClient() {
      socket.async_read_some(asio::buffer(sink), [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) {
          return self->close(false);
        }
        self->watchClient();
      });
    }

    void pump() {
      if (closed || writing) {
        return;
      }
      const auto now = Clock::now();
      const auto gap = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / kMaxStreamRate));
      if (now - last_send < gap) {
        arm(last_send + gap);
        return;
      }
      if (auto msg = srv.state.deltaText(cursor)) {
        out = "data: " + *msg + "\n\n";
        last_send = now;
        write();
      } else if (now - last_write > std::chrono::seconds(15)) {
        out = ": keep-alive\n\n"; // a comment: tells a dead client apart from a quiet run
        write();
      } else {
        arm(now + std::chrono::seconds(15));
      }
    }

    void arm(Clock::time_point when) {
      timer.expires_at(when);
      timer.async_wait([self = shared_from_this()](beast::error_code ec) {
        if (!ec) {
          self->pump();
        }
      });
    }

    void write() {
      writing = true;
      write_timer.expires_after(srv.opt.io_timeout);
      write_timer.async_wait([self = shared_from_this()](beast::error_code ec) {
        if (!ec && self->writing) {
          self->srv.log->warn("closed the stream of {}, which read nothing for {} ms", self->peer, self->srv.opt.io_timeout.count());
          self->close(true);
        }
      });
      asio::async_write(socket, asio::buffer(out), [self = shared_from_this()](beast::error_code ec, std::size_t) {
        self->writing = false;
        self->write_timer.cancel();
        if (ec) {
          return self->close(false);
        }
        self->last_write = Clock::now();
        self->pump();
      });
    }

    /// abort: a reset, not a close: what the kernel still holds for a client that does not read
    /// is dropped at once, not kept until it reads.
    void close(bool abort) {
      if (closed) {
        return;
      }
      closed = true;
      timer.cancel();
      write_timer.cancel();
      beast::error_code ignored;
      if (abort) {
        socket.set_option(asio::socket_base::linger(true, 0), ignored);
      } else {
        socket.shutdown(tcp::socket::shutdown_both, ignored);
      }
      socket.close(ignored);
    }
  };

  void accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec == asio::error::operation_aborted) {
        return;
      }
      if (!ec) {
        if (clients >= opt.max_clients) {
          // Answer at once and close; the connection does not count.
          auto s = std::make_shared<Session>(*this, std::move(socket));
          s->refuse(plain(http::status::service_unavailable, 11, "too many connections"));
        } else {
          std::make_shared<Session>(*this, std::move(socket))->start();
        }
      }
      accept();
    });
  }

  void pumpAll() {
    for (auto it = streams.begin(); it != streams.end();) {
      if (auto s = it->lock(); s && !s->closed) {
        s->pump();
        ++it;
      } else {
        it = streams.erase(it);
      }
    }
  }
};

void HttpServer::Impl::Session::toStream(bool head_only) {
  if (head_only) {
    http::response<http::string_body> res{http::status::ok, 11};
    commonHeaders(res);
    res.set(http::field::content_type, "text/event-stream");
    return send(std::move(res), false);
  }
  stream.expires_never();
  auto s = std::make_shared<Stream>(srv, stream.release_socket());
  srv.streams.push_back(s);
  s->start();
}

HttpServer::HttpServer(const ServerOptions& options, ViewState& state, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(options, state, std::move(log))) {
  beast::error_code ec;
  const auto address = asio::ip::make_address(options.bind, ec);
  if (ec) {
    throw std::runtime_error("option '--bind': '" + options.bind + "' is not an IP address");
  }
  const tcp::endpoint ep{address, options.port};
  auto& a = impl_->acceptor;
  a.open(ep.protocol(), ec);
  if (!ec) {
    a.set_option(asio::socket_base::reuse_address(true), ec);
    a.bind(ep, ec);
  }
  if (!ec) {
    a.listen(asio::socket_base::max_listen_connections, ec);
  }
  if (ec) {
    throw std::runtime_error("cannot listen on " + options.bind + ":" + std::to_string(options.port) + ": " + ec.message());
  }
  impl_->accept();
}

HttpServer::~HttpServer() = default;

std::uint16_t HttpServer::port() const { return impl_->acceptor.local_endpoint().port(); }

void HttpServer::run() { impl_->ioc.run(); }

void HttpServer::stop() {
  asio::post(impl_->ioc, [this] {
    beast::error_code ignored;
    impl_->acceptor.close(ignored);
    for (auto& w : impl_->streams) {
      if (auto s = w.lock()) {
        s->close(false);
      }
    }
    impl_->ioc.stop();
  });
}

void HttpServer::notify() {
  asio::post(impl_->ioc, [this] { impl_->pumpAll(); });
}

} // namespace swarmnet::view
