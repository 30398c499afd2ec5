#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "common/result.h"

namespace lidarmap::sensor {

// A blocking TCP socket with timeouts (POSIX). Move-only.
class TcpSocket {
 public:
  TcpSocket() = default;
  explicit TcpSocket(int fd) : fd_(fd) {}
  ~TcpSocket();
  TcpSocket(TcpSocket&& o) noexcept;
  TcpSocket& operator=(TcpSocket&& o) noexcept;
  TcpSocket(const TcpSocket&) = delete;
  TcpSocket& operator=(const TcpSocket&) = delete;

  // Connects with a timeout; resolves host names and dotted addresses.
  Status connect(const std::string& host, uint16_t port, std::chrono::milliseconds timeout);
  // Writes all bytes (or fails).
  Status sendAll(const std::string& data);
  Status sendAll(const char* data, std::size_t n);
  // Reads what is available, waiting up to `timeout`. Returns the byte count (0 on timeout);
  // a failure when the peer closed or the socket broke.
  Result<std::size_t> receive(char* buf, std::size_t cap, std::chrono::milliseconds timeout);
  void close();
  void shutdown();  // wakes a blocked reader on another thread
  bool isOpen() const { return fd_ >= 0; }
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

// A listening socket.
class TcpListener {
 public:
  TcpListener() = default;
  ~TcpListener();
  TcpListener(const TcpListener&) = delete;
  TcpListener& operator=(const TcpListener&) = delete;
  // port 0: the system picks an ephemeral port; see port().
  Status listen(const std::string& host, uint16_t port);
  // Waits up to `timeout` for a connection; an invalid socket on timeout.
  Result<TcpSocket> accept(std::chrono::milliseconds timeout);
  uint16_t port() const { return port_; }
  // The IPv4 address it is bound to, as the system reports it (e.g. "127.0.0.1"); empty when
  // not listening.
  const std::string& address() const { return address_; }
  void close();

 private:
  int fd_ = -1;
  uint16_t port_ = 0;
  std::string address_;
};

}  // namespace lidarmap::sensor
