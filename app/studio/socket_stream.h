#pragma once
// One HTTP connection as httplib reads and writes it, after the request head gate
// (request_head_gate.h): the bytes the gate already read come first, then the socket. Every wait
// also ends when the server stops (its stop descriptor becomes readable), and all of a request's
// reads must end within a deadline, so a client trickling its body cannot hold a worker longer;
// likewise the answer's waits for room to send (StreamTimeouts::all_writes).
#include <chrono>
#include <cstdint>
#include <string>

#include "app/studio/request_head_gate.h"
// last: see http.h
#include "app/studio/http.h"

namespace lp::studio {

class GatedSocketStream : public httplib::Stream {
 public:
  GatedSocketStream(int fd, std::string head, int stop_fd, StreamTimeouts timeouts);
  bool is_readable() const override;
  bool is_writable() const override;
  ssize_t read(char* ptr, std::size_t size) override;
  ssize_t write(const char* ptr, std::size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  socket_t socket() const override { return fd_; }

 private:
  // Waits for `events` on the socket up to `limit`; false on a timeout, an error or a stop.
  bool wait_for(short events, std::chrono::milliseconds limit) const;
  // Waits for room to send, within the write timeout and what is left of the answer's budget.
  bool wait_to_send() const;

  const int fd_;
  std::string head_;
  std::size_t head_at_ = 0;
  const int stop_fd_;
  const StreamTimeouts timeouts_;
  const std::chrono::steady_clock::time_point reads_end_;
  // The answer's waits for room so far, and its bytes sent; mutable: is_writable() waits too.
  mutable std::chrono::steady_clock::duration write_waits_{};
  std::uint64_t sent_ = 0;
};

}  // namespace lp::studio
