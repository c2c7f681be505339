#pragma once
// The studio's front door (issue #29, item 8): one thread accepts every connection and holds it,
// without a worker, until its whole request head has arrived. httplib gave each connection a
// worker at accept, and a client sending half a request line held it until the 5 s read timeout:
// 650 such clients, reconnecting when cut off, made every normal request wait 29 s. Here a head
// must be complete within a deadline (then 408), and the waiting connections are capped per
// client address and in all, the oldest closed first (503), so a flood delays nobody else's
// fresh connection. Only a complete head reaches a worker.
#include <sys/socket.h>

#include <chrono>
#include <functional>
#include <list>
#include <string>
#include <unordered_map>

namespace lp::studio {

struct HeadGateOptions {
  double head_deadline_s = 2.0;  // from accept to the blank line that ends the head
  int per_address = 1024;        // connections from one address waiting for their head
  int max_waiting = 4096;        // and from all (lowered to a quarter of the descriptor limit)
  std::size_t max_head = 16384;  // bytes read before handing on regardless (httplib answers 4xx)
};

// What a worker waits for once it has a connection's head (app/studio/socket_stream.h).
struct StreamTimeouts {
  std::chrono::milliseconds read{5000};        // each wait for the client's next bytes
  std::chrono::milliseconds write{5000};       // each wait for room to send
  std::chrono::milliseconds all_reads{60000};  // the whole request after its head (an upload)
  // All of the answer's waits for room, beyond what its bytes earn: each byte sent earns
  // 1/write_bytes_per_s s more. A client reading a byte every 4.9 s held a worker as long as it
  // liked; now one that takes less than 64 KiB/s (a 512 kbit/s link) is cut 60 s behind that
  // pace, however large the answer (files reach 256 MiB). Waits, not wall time: an event stream
  // lasts as long as its job, and waits only when its client stops reading.
  std::chrono::milliseconds all_writes{60000};
  std::size_t write_bytes_per_s = 65536;
};

// The address of a socket's peer (or, local, its own) as text, and its port.
std::string socket_address_text(int fd, bool local, int* port = nullptr);

class RequestHeadGate {
 public:
  // Takes each connection whose head is complete, with the bytes already read from it; owns the fd.
  using Handoff = std::function<void(int fd, std::string head)>;
  RequestHeadGate(int listen_fd, HeadGateOptions options, Handoff handoff);
  ~RequestHeadGate();
  RequestHeadGate(const RequestHeadGate&) = delete;
  RequestHeadGate& operator=(const RequestHeadGate&) = delete;

  void run();   // until stop(); closes the connections still waiting
  void stop();  // from any thread

 private:
  struct Waiting {
    int fd;
    std::string address;
    std::chrono::steady_clock::time_point deadline;
    std::string bytes;
  };
  using List = std::list<Waiting>;

  void accept_all();
  void admit(int fd, std::string address);
  void read_from(List::iterator it);
  void expire(std::chrono::steady_clock::time_point now);
  void close_with(List::iterator it, int status, const std::string& message);
  List::iterator forget(List::iterator it);
  int wait_ms(std::chrono::steady_clock::time_point now) const;

  const int listen_fd_;
  HeadGateOptions options_;
  Handoff handoff_;
  int epoll_fd_ = -1;
  int wake_fd_ = -1;
  List waiting_;  // in accept order, which is deadline order
  std::unordered_map<int, List::iterator> by_fd_;
  std::unordered_map<std::string, int> per_address_;
};

}  // namespace lp::studio
