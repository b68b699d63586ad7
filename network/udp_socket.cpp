#include "network/udp_socket.h"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace twin::network {
namespace {

[[noreturn]] void Fail(const std::string& what) { throw UdpError(what + ": " + std::strerror(errno)); }

}  // namespace

bool Endpoint::IsLoopback() const { return (ntohl(addr.sin_addr.s_addr) >> 24) == 127; }

std::uint16_t Endpoint::port() const { return ntohs(addr.sin_port); }

std::string Endpoint::ToString() const {
  char host[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &addr.sin_addr, host, sizeof host);
  return std::string(host) + ":" + std::to_string(port());
}

Endpoint ParseEndpoint(const std::string& text) {
  const size_t colon = text.rfind(':');
  const std::string bad = "'" + text + "' is not HOST:PORT with an IPv4 address and a port 0-65535";
  if (colon == std::string::npos || colon + 1 == text.size()) throw UdpError(bad);
  std::string host = text.substr(0, colon);
  if (host == "localhost") host = "127.0.0.1";
  const std::string port = text.substr(colon + 1);
  if (port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) > 65535) {
    throw UdpError(bad);
  }
  Endpoint e;
  e.addr.sin_family = AF_INET;
  e.addr.sin_port = htons(static_cast<std::uint16_t>(std::stoi(port)));
  if (inet_pton(AF_INET, host.c_str(), &e.addr.sin_addr) != 1) throw UdpError(bad);
  return e;
}

UdpSocket::UdpSocket(const Endpoint& local) {
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) Fail("socket");
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&local.addr), sizeof local.addr) != 0) {
    const int e = errno;
    close(fd_);
    errno = e;
    Fail("cannot bind " + local.ToString());
  }
}

UdpSocket::~UdpSocket() { close(fd_); }

Endpoint UdpSocket::local() const {
  Endpoint e;
  socklen_t len = sizeof e.addr;
  if (getsockname(fd_, reinterpret_cast<sockaddr*>(&e.addr), &len) != 0) Fail("getsockname");
  return e;
}

void UdpSocket::SendTo(const Endpoint& to, const void* data, std::size_t size) const {
  // a full send buffer or a peer's port closed (ECONNREFUSED from an earlier datagram)
  // is the network's loss, which the protocol tolerates
  if (sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&to.addr), sizeof to.addr) < 0 &&
      errno != ECONNREFUSED && errno != EAGAIN && errno != ENOBUFS) {
    Fail("sending to " + to.ToString());
  }
}

long UdpSocket::Receive(void* data, std::size_t capacity, std::chrono::nanoseconds timeout, Endpoint& from) const {
  pollfd p{fd_, POLLIN, 0};
  const std::int64_t ns = std::max<std::int64_t>(0, timeout.count());
  const timespec wait{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
  const int ready = ppoll(&p, 1, &wait, nullptr);
  if (ready < 0 && errno != EINTR) Fail("poll");
  if (ready <= 0) return -1;
  socklen_t len = sizeof from.addr;
  const ssize_t n = recvfrom(fd_, data, capacity, MSG_TRUNC, reinterpret_cast<sockaddr*>(&from.addr), &len);
  if (n < 0) {
    if (errno == EINTR || errno == EAGAIN || errno == ECONNREFUSED) return -1;
    Fail("receiving");
  }
  return static_cast<long>(n);
}

}  // namespace twin::network
