#include "atomic_output_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace raymcl::tools {

AtomicOutputFile::AtomicOutputFile(std::string path)
    : path_(std::move(path)), temp_path_(path_ + ".partial-" + std::to_string(getpid())) {}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) std::remove(temp_path_.c_str());
}

std::string AtomicOutputFile::with_real_name(std::string message) const {
  for (std::size_t at = message.find(temp_path_); at != std::string::npos;
       at = message.find(temp_path_, at + path_.size()))
    message.replace(at, temp_path_.size(), path_);
  return message;
}

void AtomicOutputFile::commit() {
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0)
    throw std::runtime_error(path_ + ": cannot write (" + std::strerror(errno) + ")");
  committed_ = true;
}

void AtomicOutputFile::check_writable() const {
  std::FILE* file = std::fopen(temp_path_.c_str(), "wb");
  if (file == nullptr)
    throw std::runtime_error(path_ + ": cannot open for writing: " + std::strerror(errno));
  std::fclose(file);
  std::remove(temp_path_.c_str());
}

}  // namespace raymcl::tools
