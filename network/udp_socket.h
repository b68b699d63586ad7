// One IPv4 UDP socket for the twin's protocol (wire.h): bound to a local address,
// sending to and receiving from peers, every wait bounded. Errors throw UdpError with
// the system's reason.
#pragma once

#include <netinet/in.h>

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace twin::network {

class UdpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// an IPv4 address and port
struct Endpoint {
  sockaddr_in addr{};
  bool operator==(const Endpoint& o) const {
    return addr.sin_addr.s_addr == o.addr.sin_addr.s_addr && addr.sin_port == o.addr.sin_port;
  }
  bool operator!=(const Endpoint& o) const { return !(*this == o); }
  bool IsLoopback() const;
  std::uint16_t port() const;
  std::string ToString() const;  // "127.0.0.1:5000"
};
// "HOST:PORT" with a dotted IPv4 address or "localhost"; throws UdpError naming the text
Endpoint ParseEndpoint(const std::string& text);

class UdpSocket {
 public:
  // bound to `local` (port 0: one the system picks)
  explicit UdpSocket(const Endpoint& local);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  Endpoint local() const;
  void SendTo(const Endpoint& to, const void* data, std::size_t size) const;
  // waits at most `timeout` for a datagram: its full size, of which at most `capacity`
  // bytes are stored (a longer one is cut, and its size tells), or -1 when none came
  long Receive(void* data, std::size_t capacity, std::chrono::nanoseconds timeout, Endpoint& from) const;

 private:
  int fd_ = -1;
};

}  // namespace twin::network
