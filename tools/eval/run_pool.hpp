#pragma once
/// \file run_pool.hpp
/// Runs independent tasks in forked child processes, at most `jobs` at a time, each child
/// talking to the parent over its own pipe in framed records (type byte, length, payload).
/// Processes, not threads: every Monte Carlo run gets its own Embree device, TBB arena and
/// address space, so runs cannot disturb each other and a crashing run is just a failed run.
/// The parent must not have started TBB or Embree (threads do not survive fork()).
#include <cstddef>
#include <functional>
#include <string>

namespace raymcl::eval {

/// The child's end of its pipe.
class ChildChannel {
 public:
  explicit ChildChannel(int fd) : fd_(fd) {}
  /// Sends one record; false when the parent has gone.
  bool send(char type, const void* data, std::size_t size);
  bool send(char type, const std::string& text) { return send(type, text.data(), text.size()); }

 private:
  int fd_;
};

struct PoolCallbacks {
  /// Runs in the child; its return value is the child's exit code.
  std::function<int(int task, ChildChannel& channel)> child;
  /// In the parent, for every record a child sent.
  std::function<void(int task, char type, const std::string& payload)> on_record;
  /// In the parent, when a child has exited (wait status as from waitpid).
  std::function<void(int task, int wait_status)> on_exit;
};

/// Runs tasks 0 .. count-1 (in that order) with up to `jobs` children at once; returns when all
/// have exited. Throws std::runtime_error when pipe() or fork() fails.
void run_in_processes(int count, int jobs, const PoolCallbacks& callbacks);

}  // namespace raymcl::eval
