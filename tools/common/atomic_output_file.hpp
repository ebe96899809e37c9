#pragma once
/// \file atomic_output_file.hpp
/// An output file written under a temporary name beside its destination and renamed onto it
/// only when complete, so that a run that fails half way leaves nothing half-written behind
/// (and an older file of that name untouched). rename(2) within one folder is atomic.
#include <stdexcept>
#include <string>

namespace raymcl::tools {

class AtomicOutputFile {
 public:
  /// Names the temporary "<path>.partial-<pid>" (nothing is created yet).
  explicit AtomicOutputFile(std::string path);
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  /// Where the writer writes.
  const std::string& temp_path() const { return temp_path_; }
  /// Where the file ends up.
  const std::string& path() const { return path_; }
  /// Renames the temporary onto the destination; throws std::runtime_error naming the path.
  void commit();
  /// Creates and removes the temporary, so that a command can say at once that the file cannot
  /// be written (a missing folder, no permission) rather than after its work; throws
  /// std::runtime_error naming path().
  void check_writable() const;

  /// Runs writer(temp_path()); a std::runtime_error it throws comes out naming path() where it
  /// named the temporary (the user knows the file by that name).
  template <class Writer>
  void write(Writer&& writer) {
    try {
      writer(temp_path_);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(with_real_name(e.what()));
    }
  }

 private:
  std::string with_real_name(std::string message) const;

  std::string path_, temp_path_;
  bool committed_ = false;
};

}  // namespace raymcl::tools
