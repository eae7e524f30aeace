#include "process/progress_line.hpp"

#include "process/progress_channel.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <unistd.h>

namespace gambench::host {

ProgressRate progress_rate(std::size_t done, std::size_t total, double elapsed, std::size_t first_done) {
  ProgressRate rate;
  if (done <= first_done || elapsed <= 0) return rate;
  rate.per_second = static_cast<double>(done - first_done) / elapsed;
  rate.eta_seconds = static_cast<double>(total - std::min(done, total)) / rate.per_second;
  return rate;
}

namespace {

std::string format_with_rate(const std::string& label, std::size_t done, std::size_t total, const std::string& unit,
                             const std::string& detail, const ProgressRate& rate) {
  std::string text = label + " " + std::to_string(done) + "/" + std::to_string(total) + " " + unit;
  if (!detail.empty()) text += ", " + detail;
  char rate_text[32];
  std::snprintf(rate_text, sizeof(rate_text), rate.per_second >= 10 ? "%.0f" : "%.2f", rate.per_second);
  text += std::string(" | ") + rate_text + " " + unit + "/s, eta ";
  if (rate.eta_seconds < 0) return text + "?";
  return text + std::to_string(std::lround(rate.eta_seconds)) + " s";
}

}  // namespace

std::string format_progress(const std::string& label, std::size_t done, std::size_t total, const std::string& unit,
                            const std::string& detail, double elapsed, std::size_t first_done) {
  return format_with_rate(label, done, total, unit, detail, progress_rate(done, total, elapsed, first_done));
}

ProgressLine::ProgressLine(std::ostream& out, bool terminal, double log_every_seconds, Clock clock)
    : out_(&out), terminal_(terminal), log_every_(log_every_seconds), clock_(std::move(clock)) {
  if (!clock_) {
    clock_ = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    };
  }
  start_ = clock_();  // the rate counts the time to the first item too
}

ProgressLine ProgressLine::on_stderr() { return ProgressLine(std::cerr, isatty(STDERR_FILENO) != 0); }

ProgressLine::~ProgressLine() { finish(); }

void ProgressLine::update(const std::string& label, std::size_t done, std::size_t total, const std::string& unit,
                          const std::string& detail) {
  const double now = clock_();
  const ProgressRate rate = progress_rate(done, total, now - start_, first_done_);
  publish_progress({label, done, total, rate.eta_seconds});
  const std::string text = format_with_rate(label, done, total, unit, detail, rate);
  if (terminal_) {
    *out_ << "\r" << text << "\033[K" << std::flush;
    open_ = true;
    return;
  }
  const bool last = done >= total;
  if (last || last_logged_ < 0 || now - last_logged_ >= log_every_) {
    *out_ << text << "\n" << std::flush;
    last_logged_ = now;
  }
}

void ProgressLine::note(const std::string& line) {
  if (open_) *out_ << "\r\033[K";
  *out_ << line << "\n" << std::flush;
  open_ = false;  // redrawn by the next update
}

void ProgressLine::restart(std::size_t first_done) {
  finish();
  start_ = clock_();
  last_logged_ = -1;
  first_done_ = first_done;
}

void ProgressLine::finish() {
  if (open_) *out_ << "\n" << std::flush;
  open_ = false;
}

}  // namespace gambench::host
