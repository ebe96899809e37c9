#include "run_pool.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace raymcl::eval {

namespace {

constexpr std::size_t kHeader = 5;  // type byte + uint32 length (native order: same binary)

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

struct Child {
  int task = 0;
  pid_t pid = -1;
  int fd = -1;
  std::string buffer;  ///< Bytes received, not yet a whole record.
};

void deliver_records(Child& child, const PoolCallbacks& callbacks) {
  std::size_t pos = 0;
  while (child.buffer.size() - pos >= kHeader) {
    std::uint32_t length = 0;
    std::memcpy(&length, child.buffer.data() + pos + 1, sizeof length);
    if (child.buffer.size() - pos - kHeader < length) break;
    if (callbacks.on_record)
      callbacks.on_record(child.task, child.buffer[pos],
                          child.buffer.substr(pos + kHeader, length));
    pos += kHeader + length;
  }
  child.buffer.erase(0, pos);
}

Child start_child(int task, const PoolCallbacks& callbacks, const std::vector<Child>& running) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(e));
  }
  if (pid == 0) {
    ::close(fds[0]);
    for (const Child& other : running) ::close(other.fd);
    int code = 1;
    try {
      ChildChannel channel(fds[1]);
      code = callbacks.child(task, channel);
    } catch (...) {
      code = 1;
    }
    std::fflush(stderr);
    ::_exit(code);  // no atexit handlers, no flushing of the parent's stdio buffers
  }
  ::close(fds[1]);
  Child child;
  child.task = task;
  child.pid = pid;
  child.fd = fds[0];
  return child;
}

}  // namespace

bool ChildChannel::send(char type, const void* data, std::size_t size) {
  std::string record(kHeader + size, '\0');
  record[0] = type;
  const auto length = static_cast<std::uint32_t>(size);
  std::memcpy(record.data() + 1, &length, sizeof length);
  if (size > 0) std::memcpy(record.data() + kHeader, data, size);
  return write_all(fd_, record.data(), record.size());
}

void run_in_processes(int count, int jobs, const PoolCallbacks& callbacks) {
  if (jobs < 1) jobs = 1;
  std::vector<Child> running;
  int next = 0;
  std::vector<char> chunk(1 << 16);
  while (next < count || !running.empty()) {
    while (next < count && static_cast<int>(running.size()) < jobs)
      running.push_back(start_child(next++, callbacks, running));

    std::vector<pollfd> fds;
    for (const Child& c : running) fds.push_back({c.fd, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    }
    for (std::size_t i = fds.size(); i-- > 0;) {
      if (fds[i].revents == 0) continue;
      Child& c = running[i];
      const ssize_t n = ::read(c.fd, chunk.data(), chunk.size());
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      if (n > 0) {
        c.buffer.append(chunk.data(), static_cast<std::size_t>(n));
        deliver_records(c, callbacks);
        continue;
      }
      // EOF (or a read error): the child is done.
      ::close(c.fd);
      int status = 0;
      while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
      }
      if (callbacks.on_exit) callbacks.on_exit(c.task, status);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }
}

}  // namespace raymcl::eval
