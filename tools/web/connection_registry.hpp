#pragma once
/// \file connection_registry.hpp
/// Every open connection, so that they can be counted against --max-connections and all be
/// closed at shutdown (their pending operations then finish and the sessions go away while the
/// rest of the server still exists).
#include <cstddef>
#include <unordered_set>

namespace raymcl::web {

class Connection {
 public:
  virtual ~Connection() = default;
  /// Closes the socket now; pending reads and writes end with an error.
  virtual void abort() = 0;
};

class ConnectionRegistry {
 public:
  void add(Connection* c) { open_.insert(c); }
  void remove(Connection* c) { open_.erase(c); }
  std::size_t size() const { return open_.size(); }
  void abort_all() {
    // abort() does not remove (the sessions do when they are destroyed), so iterate a copy.
    const auto open = open_;
    for (Connection* c : open) c->abort();
  }

 private:
  std::unordered_set<Connection*> open_;
};

}  // namespace raymcl::web
