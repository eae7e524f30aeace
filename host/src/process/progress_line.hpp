// One progress format for the long commands (collect, expert, evaluation):
//   "<label> <done>/<total> <unit>[, <detail>] | <rate> <unit>/s, eta <seconds> s"
// rewritten in place on a terminal, and written as a line at most every `log_every`
// seconds (and for the last item) in a log file, where `gambench run` reads a child's
// progress from the last line (training's reports have the same shape).
#pragma once

#include <cstddef>
#include <functional>
#include <ostream>
#include <string>

namespace gambench::host {

// The report for `done` of `total` after `elapsed` seconds; the eta is "?" before the
// first item is done.
std::string format_progress(const std::string& label, std::size_t done, std::size_t total, const std::string& unit,
                            const std::string& detail, double elapsed);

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

 private:
  std::ostream* out_;
  bool terminal_;
  double log_every_;
  Clock clock_;
  double start_ = 0, last_logged_ = -1;
  bool open_ = false;
};

}  // namespace gambench::host
