#include "app/studio/server.h"

#include <sys/eventfd.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <condition_variable>
#include <mutex>
#include <set>

#include "app/studio/api_error.h"
#include "app/studio/assets.h"
#include "framework/core/error.h"
// last: see http.h
#include "app/studio/socket_stream.h"

namespace lp::studio {

// Named, not anonymous: Server::Impl holds one, and in a unity batch this file is not the main
// file, so GCC 12 would warn (-Wsubobject-linkage) of a field whose type has internal linkage.
namespace gated_http {

// httplib's server with lightplan's own accept loop in front (request_head_gate.h): the gate
// hands each complete request head to serve(), which answers it as httplib's own loop would.
class GatedHttpServer : public httplib::Server {
 public:
  int listening_socket() const { return svr_sock_; }
  // httplib's event-stream writes go on while this socket is open: closing it ends them.
  void close_listening() {
    const socket_t s = svr_sock_.exchange(INVALID_SOCKET);
    if (s == INVALID_SOCKET) return;
    ::shutdown(s, SHUT_RDWR);
    ::close(s);
  }
  // One request per connection: httplib 0.11 reads a pipelined second request into the first
  // one's buffer and drops it, then idled 5 s on the connection (and so after a garbage request
  // line's 400). "Connection: close" on every answer tells the client at once; on loopback a new
  // connection per request costs about 0.1 ms, and an idle one never holds a worker.
  void serve(httplib::Stream& stream) {
    bool closed = true;
    process_request(stream, true, closed, nullptr);
  }
};

}  // namespace gated_http

struct Server::Impl {
  gated_http::GatedHttpServer http;
  std::set<std::string> hosts;  // accepted Host values; origins are "http://" + one of them
  std::mutex mutex;
  std::condition_variable wake;  // stop() wakes every event stream
  bool stopping = false;
  RequestHeadGate* gate = nullptr;                         // while run() runs
  int stop_fd = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);  // readable once stopping: ends workers' waits
  ~Impl() {
    http.close_listening();
    ::close(stop_fd);
  }
};

namespace {

void send_json(httplib::Response& res, int status, const std::string& body) {
  res.status = status;
  res.set_content(body, "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  send_json(res, status, Json{{"error", message}}.dump(-1, ' ', false, Json::error_handler_t::replace));
}

// A body of this size or more (an upload: JSON bodies are at most max_body, 1 MiB) reserves its
// memory before httplib reads it; smaller ones never wait, so stopping a job that holds the whole
// budget still works.
constexpr std::uint64_t kReservedBodyFloor = std::uint64_t{1} << 20;
thread_local MemoryLedger::Hold t_request_body;  // released when its connection has been answered

// Twice the body (httplib's copy and the API's), as much as httplib accepts when chunked.
std::uint64_t server_body_bytes(const httplib::Request& req, std::uint64_t max_payload) {
  std::uint64_t n = max_payload;
  const std::string length = req.get_header_value("Content-Length");
  if (!length.empty()) {
    n = std::strtoull(length.c_str(), nullptr, 10);
  } else if (req.get_header_value("Transfer-Encoding").find("chunked") == std::string::npos) {
    return 0;
  }
  n = std::min(n, max_payload);
  return n < kReservedBodyFloor ? 0 : 2 * n;
}

// The state an event stream last sent, to send only what changed.
struct StreamState {
  std::int64_t iteration = -2;
  std::int32_t layer = 0;
  std::string key;
  std::chrono::steady_clock::time_point last_send = std::chrono::steady_clock::now();
  bool ended = false;
};

}  // namespace

Server::Server(Studio& studio, ServerOptions options)
    : studio_(studio), options_(std::move(options)), impl_(std::make_unique<Impl>()) {}

Server::~Server() { stop(); }

std::string Server::url() const {
  const std::string host = options_.host.find(':') != std::string::npos ? "[" + options_.host + "]" : options_.host;
  return "http://" + host + ":" + std::to_string(port_) + "/";
}

int Server::bind() {
  set_limits();
  guard_requests();
  route_event_streams();  // before the API's catch-all route: httplib tries routes in order
  route_files_and_api();
  listen();
  return port_;
}

void Server::set_limits() {
  httplib::Server& http = impl_->http;
  http.set_payload_max_length(std::max(studio_.options().max_body, studio_.options().max_upload));
  http.set_tcp_nodelay(true);
  // httplib's default sets SO_REUSEPORT, which lets a second studio bind a port where one
  // listens (the kernel then splits the requests between the two). SO_REUSEADDR alone still
  // lets a restarted studio take its port back from connections in TIME_WAIT.
  http.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
}

void Server::guard_requests() {
  httplib::Server& http = impl_->http;
  http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (req.path.find('\0') != std::string::npos) {  // for the page's files too, not only the API's
      send_error(res, 400, "URL path with a NUL character (%00): refused");
      return httplib::Server::HandlerResponse::Handled;
    }
    // DNS rebinding: a page from elsewhere that resolved its name to 127.0.0.1 sends its own Host.
    const std::string host = req.get_header_value("Host");
    if (!impl_->hosts.count(host)) {
      send_error(
          res, host.empty() ? 400 : 403,
          host.empty() ? "missing Host header" : "Host '" + host + "' is not this studio's (open " + url() + ")");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.has_header("Origin")) {
      const std::string origin = req.get_header_value("Origin");
      if (origin.rfind("http://", 0) != 0 || !impl_->hosts.count(origin.substr(7))) {
        send_error(res, 403, "cross-site request from '" + origin + "' refused");
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    if (const std::uint64_t body =
            server_body_bytes(req, std::max(studio_.options().max_body, studio_.options().max_upload))) {
      try {
        const std::string length = req.get_header_value("Content-Length");
        t_request_body = studio_.reserve_for_request(
            body, length.empty() ? "a chunked request body" : "a request body of " + length + " bytes");
      } catch (const ApiError& e) {
        send_error(res, e.status(), e.what());
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty())
      send_error(
          res, res.status,
          res.status == 413 ? "request body too large" : "bad request (HTTP " + std::to_string(res.status) + ")");
  });
  http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    send_error(res, 500, "internal error");
  });
}

void Server::route_files_and_api() {
  httplib::Server& http = impl_->http;
  auto serve_asset = [](const std::string& name, httplib::Response& res) {
    const Asset* a = find_asset(name);
    if (!a) return send_error(res, 404, name + ": no such file");
    res.set_content(std::string(a->bytes), std::string(a->content_type).c_str());
    res.set_header("Cache-Control", "no-cache");
  };
  http.Get("/", [serve_asset](const httplib::Request&, httplib::Response& res) { serve_asset("index.html", res); });
  http.Get(R"(/static/([A-Za-z0-9_.-]+))",
           [serve_asset](const httplib::Request& req, httplib::Response& res) { serve_asset(req.matches[1], res); });

  // The server's own state, for the load test: open event streams.
  http.Get("/api/server", [this](const httplib::Request&, httplib::Response& res) {
    send_json(res, 200, Json{{"streams", streams_.load()}, {"max_streams", options_.max_streams}}.dump());
  });

  auto api = [this](const httplib::Request& req, httplib::Response& res) {
    ApiRequest a;
    a.method = req.method;
    a.path = req.path;
    a.params.insert(req.params.begin(), req.params.end());
    a.body = req.body;
    const ApiResponse out = studio_.handle(a);
    res.status = out.status;
    res.set_content(out.body, out.content_type.c_str());
    res.set_header("Cache-Control", "no-store");
  };
  http.Get(R"(/api/.*)", api);
  http.Post(R"(/api/.*)", api);
}

void Server::route_event_streams() {
  httplib::Server& http = impl_->http;
  http.Get(R"(/api/jobs/([0-9]{1,9})/events)", [this](const httplib::Request& req, httplib::Response& res) {
    std::shared_ptr<Job> job = studio_.job(req.matches[1]);
    if (!job) return send_error(res, 404, "no job '" + std::string(req.matches[1]) + "'");
    if (streams_.fetch_add(1) >= options_.max_streams) {
      streams_.fetch_sub(1);
      return send_error(res, 429, std::to_string(options_.max_streams) + " event streams are open: close one");
    }
    res.set_header("Cache-Control", "no-store");
    auto state = std::make_shared<StreamState>();
    const auto interval = std::chrono::duration<double>(options_.event_interval_s);
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, job, state, interval](std::size_t, httplib::DataSink& sink) {
          if (state->ended) {
            sink.done();
            return true;
          }
          {
            std::unique_lock lock(impl_->mutex);
            impl_->wake.wait_for(lock, interval, [&] { return impl_->stopping; });
            if (impl_->stopping) return false;
          }
          Json s = studio_.job_state(*job, state->iteration, state->layer);
          const std::string key = s["state"].get<std::string>() + (s["paused"].get<bool>() ? "p" : "") + "/" +
                                  s["layer"].dump() + "/" + s["iteration"].dump() + "/" +
                                  s["reference_version"].dump() + "/" + s["frames_done"].dump();
          const auto now = std::chrono::steady_clock::now();
          if (key == state->key) {
            if (now - state->last_send < std::chrono::seconds(2)) return true;
            state->last_send = now;
            return sink.write(": ping\n\n", 9);  // finds a client that left
          }
          state->key = key;
          state->last_send = now;
          state->iteration = s["iteration"].get<std::int64_t>();
          state->layer = s["layer"].get<std::int32_t>();
          const std::string event =
              "event: state\ndata: " + s.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n\n";
          if (!sink.write(event.data(), event.size())) return false;
          state->ended = s["state"] != "running";
          return true;
        },
        [this](bool) { streams_.fetch_sub(1); });
  });
}

void Server::listen() {
  httplib::Server& http = impl_->http;
  if (options_.port == 0) {
    port_ = http.bind_to_any_port(options_.host);
    if (port_ <= 0) fail_input("--host", options_.host + ": cannot listen there");
  } else {
    if (!http.bind_to_port(options_.host, options_.port))
      fail_input("--port", std::to_string(options_.port) + ": cannot listen on " + options_.host + " (in use?)");
    port_ = options_.port;
  }
  std::string p = ":";  // appended, not ":" + ...: GCC 12 warns falsely (-Wrestrict) on that
  p += std::to_string(port_);
  const std::string h = options_.host.find(':') != std::string::npos ? "[" + options_.host + "]" : options_.host;
  impl_->hosts = {h + p, "localhost" + p, "127.0.0.1" + p, "[::1]" + p};
}

void Server::run() {
  httplib::ThreadPool workers(static_cast<std::size_t>(options_.threads));
  RequestHeadGate gate(impl_->http.listening_socket(), options_.gate, [this, &workers](int fd, std::string head) {
    workers.enqueue([this, fd, head = std::move(head)]() mutable { serve_connection(fd, std::move(head)); });
  });
  bool stopped;
  {
    std::lock_guard lock(impl_->mutex);
    stopped = impl_->stopping;
    impl_->gate = &gate;
  }
  if (!stopped) gate.run();
  {
    std::lock_guard lock(impl_->mutex);
    impl_->gate = nullptr;
  }
  impl_->http.close_listening();
  workers.shutdown();
}

void Server::serve_connection(int fd, std::string head) {
  bool stopping;
  {
    std::lock_guard lock(impl_->mutex);
    stopping = impl_->stopping;
  }
  if (!stopping) {  // a request queued when the server stopped is not started
    GatedSocketStream stream(fd, std::move(head), impl_->stop_fd, options_.stream);
    impl_->http.serve(stream);
    t_request_body.release();
  }
  ::shutdown(fd, SHUT_RDWR);
  ::close(fd);
}

void Server::stop() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
    if (impl_->gate) impl_->gate->stop();
  }
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(impl_->stop_fd, &one, sizeof one);
  impl_->wake.notify_all();
}

}  // namespace lp::studio
