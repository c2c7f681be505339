#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "app/studio/request_head_gate.h"
// last: see http.h
#include "app/studio/socket_stream.h"

namespace lp::studio {

GatedSocketStream::GatedSocketStream(int fd, std::string head, int stop_fd, StreamTimeouts timeouts)
    : fd_(fd), head_(std::move(head)), stop_fd_(stop_fd), timeouts_(timeouts),
      reads_end_(std::chrono::steady_clock::now() + timeouts.all_reads) {}

// Against a deadline: a wait that took its whole `limit` again after each signal (EINTR) never
// ended while signals kept coming, and held the connection open as long as they did.
bool GatedSocketStream::wait_for(short events, std::chrono::milliseconds limit) const {
  const auto end = std::chrono::steady_clock::now() + limit;
  pollfd p[2] = {{fd_, events, 0}, {stop_fd_, POLLIN, 0}};
  for (;;) {
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    const int n = ::poll(p, 2, static_cast<int>(std::max<long long>(0, left.count())));
    if (n < 0 && errno == EINTR && left.count() > 0) continue;
    return n > 0 && !(p[1].revents & POLLIN) && (p[0].revents & (events | POLLHUP | POLLERR));
  }
}

bool GatedSocketStream::is_readable() const {
  return head_at_ < head_.size() || wait_for(POLLIN, std::chrono::milliseconds(0));
}

// As httplib's own: room to send within the write timeout, and a peer that has not closed (an
// event stream learns so at its next write).
bool GatedSocketStream::is_writable() const {
  if (!wait_to_send()) return false;
  char byte;
  const ssize_t n = ::recv(fd_, &byte, 1, MSG_PEEK | MSG_DONTWAIT);
  return n != 0 && !(n < 0 && errno != EAGAIN && errno != EWOULDBLOCK);
}

ssize_t GatedSocketStream::read(char* ptr, std::size_t size) {
  if (head_at_ < head_.size()) {
    const std::size_t n = std::min(size, head_.size() - head_at_);
    std::memcpy(ptr, head_.data() + head_at_, n);
    head_at_ += n;
    if (head_at_ == head_.size()) std::string().swap(head_);
    return static_cast<ssize_t>(n);
  }
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(reads_end_ - std::chrono::steady_clock::now());
    if (left.count() <= 0 || !wait_for(POLLIN, std::min(left, timeouts_.read))) return -1;
    const ssize_t n = ::recv(fd_, ptr, size, MSG_DONTWAIT);
    if (n >= 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) return n;
  }
}

// A wait that finds room at once costs nothing; a client that keeps the socket's buffers full
// spends the budget however often it takes a little (each wait alone shorter than the timeout).
bool GatedSocketStream::wait_to_send() const {
  const double earned_s =
      static_cast<double>(sent_) / static_cast<double>(std::max<std::size_t>(1, timeouts_.write_bytes_per_s));
  const auto budget = timeouts_.all_writes + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                 std::chrono::duration<double>(std::min(earned_s, 1e9)));
  const auto left = std::chrono::ceil<std::chrono::milliseconds>(budget - write_waits_);
  if (left.count() <= 0) return false;
  const auto start = std::chrono::steady_clock::now();
  const bool room = wait_for(POLLOUT, std::min(left, timeouts_.write));
  write_waits_ += std::chrono::steady_clock::now() - start;
  return room;
}

ssize_t GatedSocketStream::write(const char* ptr, std::size_t size) {
  if (!is_writable()) return -1;
  for (;;) {
    const ssize_t n = ::send(fd_, ptr, size, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) sent_ += static_cast<std::uint64_t>(n);
    if (n >= 0 || (errno != EINTR && errno != EAGAIN && errno != EWOULDBLOCK)) return n;
    if (errno != EINTR && !wait_to_send()) return -1;
  }
}

void GatedSocketStream::get_remote_ip_and_port(std::string& ip, int& port) const {
  ip = socket_address_text(fd_, false, &port);
}

void GatedSocketStream::get_local_ip_and_port(std::string& ip, int& port) const {
  ip = socket_address_text(fd_, true, &port);
}

}  // namespace lp::studio
