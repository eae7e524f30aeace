// One progress format for the long commands (collect, expert, evaluation, training):
//   "<label> <done>/<total> <unit>[, <detail>] | <rate> <unit>/s, eta <seconds> s"
// rewritten in place on a terminal, and written as a line at most every `log_every`
// seconds (and for the last item) in a log file. Each update is also published to the
// parent that started this process, if any (process/progress_channel.hpp).
#pragma once

#include <cstddef>
#include <functional>
#include <ostream>
#include <string>

namespace gambench::host {

// Items per second and seconds left, `elapsed` seconds after `first_done` of the items
// were done (the time they took is not known, e.g. before a stage's first report).
// eta_seconds is negative while nothing has been timed: an estimate of 0 would be a lie.
struct ProgressRate {
  double per_second = 0;
  double eta_seconds = -1;
};
ProgressRate progress_rate(std::size_t done, std::size_t total, double elapsed, std::size_t first_done = 0);

// The report for `done` of `total`; the eta is "?" before anything has been timed.
std::string format_progress(const std::string& label, std::size_t done, std::size_t total, const std::string& unit,
                            const std::string& detail, double elapsed, std::size_t first_done = 0);

class ProgressLine final {
 public:
  using Clock = std::function<double()>;  // seconds, monotonic
  ProgressLine(std::ostream& out, bool terminal, double log_every_seconds = 10.0, Clock clock = {});
  // On stderr, in place when stderr is a terminal.
  static ProgressLine on_stderr();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  // Not movable: a moved-from line would end the same terminal line again. Returned by
  // value through guaranteed copy elision only.
  ProgressLine(ProgressLine&&) = delete;
  ~ProgressLine();

  void update(const std::string& label, std::size_t done, std::size_t total, const std::string& unit,
              const std::string& detail = "");
  // A line of its own (a failure, a warning) that does not run into the progress line.
  void note(const std::string& line);
  // Ends an in-place line; further updates start a new one.
  void finish();
  // A new stage whose first update already counts `first_done` items: ends the line and
  // times the rate from now.
  void restart(std::size_t first_done);

 private:
  std::ostream* out_;
  bool terminal_;
  double log_every_;
  Clock clock_;
  double start_ = 0, last_logged_ = -1;
  std::size_t first_done_ = 0;
  bool open_ = false;
};

}  // namespace gambench::host
