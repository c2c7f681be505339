#pragma once
// The studio's HTTP server (cpp-httplib): the page's files, the JSON API of Studio, and each
// job's Server-Sent Events stream. Requests must name this server in Host (DNS rebinding) and,
// when they carry an Origin, come from it (cross-site requests); bodies are capped. Every
// refusal is a 4xx with a JSON {"error"} body.
#include <atomic>
#include <memory>
#include <string>

#include "app/studio/studio.h"

namespace lp::studio {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8765;          // 0: any free port
  int threads = 96;         // HTTP worker threads: every open event stream holds one
  int max_streams = 64;     // event streams at once (more get 429)
  double event_interval_s = 0.1;  // at most this often per stream (10 updates/s)
};

class Server {
 public:
  Server(Studio& studio, ServerOptions options);
  ~Server();
  // Binds the socket; InputError naming --host/--port if it cannot. Returns the port.
  int bind();
  void run();   // serves until stop()
  void stop();  // from any thread (a signal watcher)
  std::string url() const;
  int open_streams() const { return streams_.load(); }

 private:
  struct Impl;
  Studio& studio_;
  ServerOptions options_;
  int port_ = 0;
  std::atomic<int> streams_{0};
  std::unique_ptr<Impl> impl_;
};

}  // namespace lp::studio
