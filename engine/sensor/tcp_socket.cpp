#include "sensor/tcp_socket.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace lidarmap::sensor {
namespace {

std::string errnoText(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

bool setNonBlocking(int fd, bool on) {
  const int flags = fcntl(fd, F_GETFL, 0);
  if (flags < 0) return false;
  return fcntl(fd, F_SETFL, on ? (flags | O_NONBLOCK) : (flags & ~O_NONBLOCK)) == 0;
}

}  // namespace

TcpSocket::~TcpSocket() { close(); }

TcpSocket::TcpSocket(TcpSocket&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }

TcpSocket& TcpSocket::operator=(TcpSocket&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

void TcpSocket::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

void TcpSocket::shutdown() {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
}

Status TcpSocket::connect(const std::string& host, uint16_t port, std::chrono::milliseconds timeout) {
  close();
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const std::string port_str = std::to_string(port);
  if (int rc = getaddrinfo(host.c_str(), port_str.c_str(), &hints, &res); rc != 0) {
    return Status::failure("cannot resolve " + host + ": " + gai_strerror(rc));
  }
  std::string last_error = "no address for " + host;
  for (addrinfo* ai = res; ai; ai = ai->ai_next) {
    int fd = ::socket(ai->ai_family, ai->ai_socktype | SOCK_CLOEXEC, ai->ai_protocol);
    if (fd < 0) {
      last_error = errnoText("socket");
      continue;
    }
    setNonBlocking(fd, true);
    int rc = ::connect(fd, ai->ai_addr, ai->ai_addrlen);
    if (rc != 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      rc = ::poll(&p, 1, static_cast<int>(timeout.count()));
      if (rc == 0) {
        last_error = "connection to " + host + ":" + port_str + " timed out after " +
                     std::to_string(timeout.count()) + " ms";
        ::close(fd);
        continue;
      }
      int err = 0;
      socklen_t len = sizeof err;
      getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
      if (rc < 0 || err != 0) {
        last_error = "cannot connect to " + host + ":" + port_str + ": " + std::strerror(err ? err : errno);
        ::close(fd);
        continue;
      }
    } else if (rc != 0) {
      last_error = "cannot connect to " + host + ":" + port_str + ": " + std::strerror(errno);
      ::close(fd);
      continue;
    }
    setNonBlocking(fd, false);
    int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    fd_ = fd;
    freeaddrinfo(res);
    return Status::success();
  }
  freeaddrinfo(res);
  return Status::failure(last_error);
}

Status TcpSocket::sendAll(const std::string& data) { return sendAll(data.data(), data.size()); }

Status TcpSocket::sendAll(const char* data, std::size_t n) {
  if (fd_ < 0) return Status::failure("not connected");
  std::size_t sent = 0;
  while (sent < n) {
    const ssize_t rc = ::send(fd_, data + sent, n - sent, MSG_NOSIGNAL);
    if (rc < 0) {
      if (errno == EINTR) continue;
      return Status::failure(errnoText("send"));
    }
    sent += static_cast<std::size_t>(rc);
  }
  return Status::success();
}

Result<std::size_t> TcpSocket::receive(char* buf, std::size_t cap, std::chrono::milliseconds timeout) {
  if (fd_ < 0) return Result<std::size_t>::failure("not connected");
  pollfd p{fd_, POLLIN, 0};
  int rc;
  do {
    rc = ::poll(&p, 1, static_cast<int>(timeout.count()));
  } while (rc < 0 && errno == EINTR);
  if (rc < 0) return Result<std::size_t>::failure(errnoText("poll"));
  if (rc == 0) return std::size_t{0};
  const ssize_t n = ::recv(fd_, buf, cap, 0);
  if (n < 0) {
    if (errno == EINTR || errno == EAGAIN) return std::size_t{0};
    return Result<std::size_t>::failure(errnoText("recv"));
  }
  if (n == 0) return Result<std::size_t>::failure("connection closed by peer");
  return static_cast<std::size_t>(n);
}

TcpListener::~TcpListener() { close(); }

void TcpListener::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  address_.clear();
}

Status TcpListener::listen(const std::string& host, uint16_t port) {
  close();
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  const std::string h = host == "localhost" ? "127.0.0.1" : host;
  if (inet_pton(AF_INET, h.c_str(), &addr.sin_addr) != 1) {
    return Status::failure("listen address must be an IPv4 address, got '" + host + "'");
  }
  int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return Status::failure(errnoText("socket"));
  int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const std::string e = "cannot listen on " + host + ":" + std::to_string(port) + ": " + std::strerror(errno);
    ::close(fd);
    return Status::failure(e);
  }
  if (::listen(fd, 4) != 0) {
    const std::string e = errnoText("listen");
    ::close(fd);
    return Status::failure(e);
  }
  socklen_t len = sizeof addr;
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
  char text[INET_ADDRSTRLEN] = {};
  address_ = inet_ntop(AF_INET, &addr.sin_addr, text, sizeof text) ? text : "";
  fd_ = fd;
  return Status::success();
}

Result<TcpSocket> TcpListener::accept(std::chrono::milliseconds timeout) {
  if (fd_ < 0) return Result<TcpSocket>::failure("not listening");
  pollfd p{fd_, POLLIN, 0};
  const int rc = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (rc < 0 && errno != EINTR) return Result<TcpSocket>::failure(errnoText("poll"));
  if (rc <= 0) return TcpSocket();
  const int fd = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
  if (fd < 0) return Result<TcpSocket>::failure(errnoText("accept"));
  int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return TcpSocket(fd);
}

}  // namespace lidarmap::sensor
