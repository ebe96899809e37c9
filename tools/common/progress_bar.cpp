#include "progress_bar.hpp"

#include <unistd.h>

#include <cstdio>

namespace raymcl::tools {

ProgressBar::ProgressBar(std::string label, std::uint64_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled && isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(std::uint64_t done, const std::string& note) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  drawn_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  if (total_ > 0) {
    const int width = 30;
    const double fraction = done >= total_ ? 1.0 : static_cast<double>(done) / total_;
    const int filled = static_cast<int>(fraction * width);
    std::fprintf(stderr, "\r%s [%.*s%*s] %3.0f%% %llu/%llu %.1f/s %s\033[K", label_.c_str(), filled,
                 "##############################", width - filled, "", 100.0 * fraction,
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_),
                 rate, note.c_str());
  } else {
    std::fprintf(stderr, "\r%s %llu %.1f/s %s\033[K", label_.c_str(),
                 static_cast<unsigned long long>(done), rate, note.c_str());
  }
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (enabled_ && drawn_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
  drawn_ = false;
}

}  // namespace raymcl::tools
