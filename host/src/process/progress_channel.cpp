#include "process/progress_channel.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>

#include <gambench/atomic_write.hpp>

namespace gambench::host {

std::string progress_report_json(const ProgressReport& report) {
  return nlohmann::json{{"label", report.label},
                        {"done", report.done},
                        {"total", report.total},
                        {"eta_seconds", report.eta_seconds}}
      .dump();
}

std::optional<ProgressReport> parse_progress_report(const std::string& text) {
  const nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
  if (!value.is_object() || !value.contains("label") || !value["label"].is_string() ||
      !value.contains("done") || !value["done"].is_number_unsigned() || !value.contains("total") ||
      !value["total"].is_number_unsigned()) {
    return std::nullopt;
  }
  ProgressReport report{value["label"].get<std::string>(), value["done"].get<std::size_t>(),
                        value["total"].get<std::size_t>()};
  if (value.contains("eta_seconds") && value["eta_seconds"].is_number()) {
    report.eta_seconds = value["eta_seconds"].get<double>();
  }
  return report;
}

std::optional<ProgressReport> read_progress_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  return parse_progress_report(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
}

std::string describe_progress(const ProgressReport& report) {
  std::string text = report.label + " " + std::to_string(report.done) + "/" + std::to_string(report.total);
  if (report.eta_seconds >= 0) text += ", eta " + std::to_string(std::lround(report.eta_seconds)) + " s";
  return text;
}

ProgressPublisher::ProgressPublisher(std::filesystem::path file, double every_seconds, Clock clock)
    : file_(std::move(file)), every_(every_seconds), clock_(std::move(clock)) {
  if (!clock_) {
    clock_ = [] { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); };
  }
}

void ProgressPublisher::publish(const ProgressReport& report) {
  const double now = clock_();
  if (report.done < report.total && last_ >= 0 && now - last_ < every_) return;
  try {
    write_file_atomically(file_, progress_report_json(report) + "\n");
    last_ = now;
  } catch (const std::exception&) {
    // A full disk or a removed folder: the work goes on without progress reports.
  }
}

void publish_progress(const ProgressReport& report) {
  static const std::unique_ptr<ProgressPublisher> publisher = []() -> std::unique_ptr<ProgressPublisher> {
    const char* file = std::getenv(kProgressFileVariable);
    if (file == nullptr || *file == '\0') return nullptr;
    return std::make_unique<ProgressPublisher>(file);
  }();
  if (publisher) publisher->publish(report);
}

}  // namespace gambench::host
