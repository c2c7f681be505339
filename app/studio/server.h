#pragma once
// The studio's HTTP server (cpp-httplib): the page's files, the JSON API of Studio, and each
// job's Server-Sent Events stream. Requests must name this server in Host (DNS rebinding) and,
// when they carry an Origin, come from it (cross-site requests); bodies are capped. Every
// refusal is a 4xx with a JSON {"error"} body. Connections wait for their whole request head in
// one thread of lightplan's own (request_head_gate.h) before a worker takes them.
#include <atomic>
#include <memory>
#include <string>

#include "app/studio/request_head_gate.h"
#include "app/studio/studio.h"

namespace lp::studio {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8765;                // 0: any free port
  int threads = 96;               // HTTP worker threads: every open event stream holds one
  int max_streams = 64;           // event streams at once (more get 429)
  double event_interval_s = 0.1;  // at most this often per stream (10 updates/s)
  HeadGateOptions gate;           // request head deadline, waiting connections per address
  StreamTimeouts stream;          // then the body's reads and the answer's writes
};

class Server {
 public:
  Server(Studio& studio, ServerOptions options);
  ~Server();
  // Binds the socket; InputError naming --host/--port if it cannot. Returns the port.
  int bind();
  void run();   // serves until stop(); returns once every worker has finished
  void stop();  // from any thread (a signal watcher)
  std::string url() const;
  int open_streams() const { return streams_.load(); }

 private:
  struct Impl;
  void set_limits();
  void guard_requests();
  void route_files_and_api();
  void route_event_streams();
  void listen();
  void serve_connection(int fd, std::string head);
  Studio& studio_;
  ServerOptions options_;
  int port_ = 0;
  std::atomic<int> streams_{0};
  std::unique_ptr<Impl> impl_;
};

}  // namespace lp::studio
