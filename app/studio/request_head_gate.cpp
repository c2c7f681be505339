#include "app/studio/request_head_gate.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <stdexcept>
#include <thread>

namespace lp::studio {

namespace {

using Clock = std::chrono::steady_clock;

bool head_gate_head_is_complete(const std::string& bytes, std::size_t max_head) {
  return bytes.size() >= max_head || bytes.find("\r\n\r\n") != std::string::npos ||
         bytes.find("\n\n") != std::string::npos;
}

// A refusal the client may read, if its socket takes it at once: the gate never waits on a client.
void head_gate_send_refusal(int fd, int status, const std::string& message) {
  const std::string body = "{\"error\":\"" + message + "\"}";
  const std::string reason = status == 408 ? "Request Timeout" : "Service Unavailable";
  const std::string answer =
      "HTTP/1.1 " + std::to_string(status) + " " + reason +
      "\r\nContent-Type: application/json\r\nConnection: close\r\nContent-Length: " + std::to_string(body.size()) +
      "\r\n\r\n" + body;
  [[maybe_unused]] const ssize_t sent = ::send(fd, answer.data(), answer.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

int head_gate_waiting_cap(int wanted) {
  rlimit r{};
  if (::getrlimit(RLIMIT_NOFILE, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return wanted;
  return static_cast<int>(std::min<rlim_t>(static_cast<rlim_t>(wanted), std::max<rlim_t>(r.rlim_cur / 4, 16)));
}

}  // namespace

std::string socket_address_text(int fd, bool local, int* port) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  const int got = local ? ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len)
                        : ::getpeername(fd, reinterpret_cast<sockaddr*>(&a), &len);
  char text[INET6_ADDRSTRLEN] = "";
  int p = 0;
  if (got == 0 && a.ss_family == AF_INET) {
    const auto* v4 = reinterpret_cast<const sockaddr_in*>(&a);
    ::inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
    p = ntohs(v4->sin_port);
  } else if (got == 0 && a.ss_family == AF_INET6) {
    const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&a);
    ::inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
    p = ntohs(v6->sin6_port);
  }
  if (port) *port = p;
  return text;
}

RequestHeadGate::RequestHeadGate(int listen_fd, HeadGateOptions options, Handoff handoff)
    : listen_fd_(listen_fd), options_(options), handoff_(std::move(handoff)) {
  options_.max_waiting = head_gate_waiting_cap(options_.max_waiting);
  // httplib listens with a backlog of 5: under a flood of reconnections a normal client's SYN was
  // dropped and retried a second later. Listening again only changes the backlog.
  ::listen(listen_fd_, 1024);
  ::fcntl(listen_fd_, F_SETFL, ::fcntl(listen_fd_, F_GETFL) | O_NONBLOCK);
  epoll_fd_ = ::epoll_create1(EPOLL_CLOEXEC);
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (epoll_fd_ < 0 || wake_fd_ < 0) throw std::runtime_error("studio: cannot create its event queue");
  for (const int fd : {listen_fd_, wake_fd_}) {
    epoll_event e{};
    e.events = EPOLLIN;
    e.data.fd = fd;
    ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &e);
  }
}

RequestHeadGate::~RequestHeadGate() {
  for (const Waiting& w : waiting_) ::close(w.fd);
  ::close(epoll_fd_);
  ::close(wake_fd_);
}

void RequestHeadGate::stop() {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
}

int RequestHeadGate::wait_ms(Clock::time_point now) const {
  if (waiting_.empty()) return -1;
  const auto left = std::chrono::ceil<std::chrono::milliseconds>(waiting_.front().deadline - now).count();
  return static_cast<int>(std::clamp<long long>(left, 0, 60000));
}

void RequestHeadGate::run() {
  epoll_event events[256];
  for (bool stopping = false; !stopping;) {
    const int n = ::epoll_wait(epoll_fd_, events, 256, wait_ms(Clock::now()));
    if (n < 0 && errno != EINTR) break;
    for (int i = 0; i < n; ++i) {
      const int fd = events[i].data.fd;
      if (fd == wake_fd_) {
        stopping = true;
      } else if (fd == listen_fd_) {
        accept_all();
      } else if (auto it = by_fd_.find(fd); it != by_fd_.end()) {
        read_from(it->second);
      }
    }
    expire(Clock::now());
  }
  while (!waiting_.empty()) {
    const int fd = waiting_.front().fd;
    forget(waiting_.begin());
    ::close(fd);
  }
}

void RequestHeadGate::accept_all() {
  for (;;) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd >= 0) {
      admit(fd, socket_address_text(fd, false));
      continue;
    }
    if (errno == EINTR || errno == ECONNABORTED) continue;
    if ((errno == EMFILE || errno == ENFILE) && !waiting_.empty()) {
      close_with(waiting_.begin(), 503, "the studio has too many connections open: the oldest waiting one closed");
      continue;
    }
    // Out of descriptors with none of the gate's to give back (workers hold them all): accept
    // again a moment later rather than spin on the listening socket.
    if (errno == EMFILE || errno == ENFILE) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return;
  }
}

void RequestHeadGate::admit(int fd, std::string address) {
  // The oldest waiting connection of the same address goes first: a fresh connection from a
  // client sending its request at once is never the one closed while a flood goes on.
  if (per_address_[address] >= options_.per_address) {
    auto oldest =
        std::find_if(waiting_.begin(), waiting_.end(), [&](const Waiting& w) { return w.address == address; });
    close_with(oldest, 503,
               "too many connections from " + address + " are waiting to send a request: the oldest closed");
  }
  if (static_cast<int>(waiting_.size()) >= options_.max_waiting)
    close_with(waiting_.begin(), 503, "too many connections are waiting to send a request: the oldest closed");
  ++per_address_[address];
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(options_.head_deadline_s));
  auto it = waiting_.insert(waiting_.end(), Waiting{fd, std::move(address), deadline, {}});
  by_fd_[fd] = it;
  epoll_event e{};
  e.events = EPOLLIN | EPOLLRDHUP;
  e.data.fd = fd;
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &e);
  read_from(it);  // a normal client's head is usually there already
}

void RequestHeadGate::read_from(List::iterator it) {
  char buf[4096];
  for (;;) {
    const std::size_t room = std::min(sizeof buf, options_.max_head - std::min(options_.max_head, it->bytes.size()));
    const ssize_t n = room == 0 ? 0 : ::recv(it->fd, buf, room, 0);
    if (n > 0) {
      it->bytes.append(buf, static_cast<std::size_t>(n));
      if (!head_gate_head_is_complete(it->bytes, options_.max_head)) continue;
      const int fd = it->fd;
      std::string bytes = std::move(it->bytes);
      forget(it);
      handoff_(fd, std::move(bytes));
      return;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    const int fd = it->fd;  // the client left (or room ran out, which a complete head would have caught)
    forget(it);
    ::close(fd);
    return;
  }
}

void RequestHeadGate::expire(Clock::time_point now) {
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%g", options_.head_deadline_s);
  while (!waiting_.empty() && waiting_.front().deadline <= now)
    close_with(waiting_.begin(), 408, std::string("request head not complete within ") + seconds + " s: closed");
}

void RequestHeadGate::close_with(List::iterator it, int status, const std::string& message) {
  const int fd = it->fd;
  head_gate_send_refusal(fd, status, message);
  forget(it);
  ::close(fd);
}

RequestHeadGate::List::iterator RequestHeadGate::forget(List::iterator it) {
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, it->fd, nullptr);
  by_fd_.erase(it->fd);
  if (--per_address_[it->address] == 0) per_address_.erase(it->address);
  return waiting_.erase(it);
}

}  // namespace lp::studio
