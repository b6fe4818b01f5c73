#pragma once
// Progress lines for long stages: a live line on a terminal, one line per report
// in a log (Snakemake), never more often than every `interval` seconds.
#include <chrono>
#include <string>

namespace polyshear::apps {

class Progress {
 public:
  Progress(std::string stage, double interval_seconds);
  // `fraction` in [0, 1] gives the ETA; negative when the end is not known in advance.
  // The first fraction passed, throttled or not, is where this run started.
  void report(const std::string& text, double fraction, bool force = false);
  void finish();
  double elapsed() const;

 private:
  std::string stage_;
  double interval_;
  bool terminal_;
  bool live_line_open_ = false;
  double start_fraction_ = -1;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace polyshear::apps
