// How a child tells the process that started it how far it is: the latest report, as
// one JSON object in the file named by GAMBENCH_PROGRESS_FILE, replaced whole (never
// half written) at most once a second and for the last item. The parent reads
// numbers, not text meant for people.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

namespace gambench::host {

inline constexpr const char* kProgressFileVariable = "GAMBENCH_PROGRESS_FILE";

struct ProgressReport {
  std::string label;  // "policy", "evaluate", "collect put_spoon"
  std::size_t done = 0, total = 0;
  double eta_seconds = -1;  // negative: not known yet
  bool operator==(const ProgressReport&) const = default;
};

std::string progress_report_json(const ProgressReport& report);
// Nothing when the text is not a report (an empty or foreign file).
std::optional<ProgressReport> parse_progress_report(const std::string& text);
std::optional<ProgressReport> read_progress_file(const std::filesystem::path& file);
// "policy 1400/3000, eta 1463 s"; without a known eta, "policy 1400/3000".
std::string describe_progress(const ProgressReport& report);

// Writes reports to one file, throttled. A report that cannot be written is dropped:
// progress is a courtesy and never fails the work it describes.
class ProgressPublisher final {
 public:
  using Clock = std::function<double()>;  // seconds, monotonic
  explicit ProgressPublisher(std::filesystem::path file, double every_seconds = 1.0, Clock clock = {});
  void publish(const ProgressReport& report);

 private:
  std::filesystem::path file_;
  double every_;
  Clock clock_;
  double last_ = -1;
};

// Publishes to GAMBENCH_PROGRESS_FILE when it is set; does nothing otherwise.
void publish_progress(const ProgressReport& report);

}  // namespace gambench::host
