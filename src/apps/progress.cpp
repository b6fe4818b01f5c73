#include "apps/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace polyshear::apps {
namespace {

// Seconds left when `fraction` is done after `elapsed` seconds of a run that began at
// `start_fraction` (a resumed run starts part-way: its pace counts from there).
double remaining_seconds(double elapsed, double start_fraction, double fraction) {
  return elapsed * (1 - fraction) / (fraction - start_fraction);
}

}  // namespace

Progress::Progress(std::string stage, double interval_seconds)
    : stage_(std::move(stage)),
      interval_(interval_seconds),
      terminal_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::report(const std::string& text, double fraction, bool force) {
  if (start_fraction_ < 0 && fraction >= 0) start_fraction_ = fraction;
  const auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - last_).count() < interval_) return;
  last_ = now;
  const double seconds = elapsed();
  std::string eta;
  if (fraction - start_fraction_ > 1e-6 && fraction < 1) {
    const double remaining = remaining_seconds(seconds, start_fraction_, fraction);
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "  %.0f%%  ETA %.0f s", 100 * fraction, remaining);
    eta = buffer;
  }
  std::fprintf(stderr, terminal_ ? "\r[%s %6.0f s] %s%s\033[K" : "[%s %6.0f s] %s%s\n", stage_.c_str(), seconds,
               text.c_str(), eta.c_str());
  std::fflush(stderr);
  live_line_open_ = terminal_;
}

void Progress::finish() {
  if (live_line_open_) std::fputc('\n', stderr);
  live_line_open_ = false;
}

}  // namespace polyshear::apps
