#include "evaluation/episode_journal.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <iostream>
#include <gambench/atomic_write.hpp>
#include <unistd.h>

#include "config/config_loader.hpp"
#include "files/demo_file.hpp"

namespace gambench::host {
namespace {

// The first key whose values differ, for a refusal that says what changed.
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b) {
  for (const auto& [key, value] : b.items()) {
    if (!a.contains(key)) return key + " (missing in the file)";
    if (a.at(key) != value) return key + " (file: " + a.at(key).dump() + ", now: " + value.dump() + ")";
  }
  for (const auto& [key, value] : a.items()) {
    if (!b.contains(key)) return key + " (only in the file)";
  }
  return "?";
}

EpisodeRecord crashed_record(const nlohmann::json& crash) {
  EpisodeRecord record;
  record.task = crash.at("task").get<std::string>();
  record.outcome.spec = episode_spec_from_json(crash.at("spec").dump());
  record.outcome.error = "crashed with " + crash.at("signal").get<std::string>() + " in " +
                         crash.at("call").get<std::string>();
  return record;
}

// Writes all of `line` at the end of the journal; a failed write names its cause and
// what the journal keeps.
void append_all(int fd, const std::string& line, const std::filesystem::path& path, std::size_t kept) {
  if (const int error = write_fully(fd, line.data(), line.size()); error != 0) {
    throw std::runtime_error("writing " + path.string() + " failed: " + std::strerror(error) + "; the " +
                             std::to_string(kept) + " episode(s) finished before are kept in it, and a rerun " +
                             "continues after them once the file can be written");
  }
}

}  // namespace

std::filesystem::path journal_path_for(const std::filesystem::path& output) {
  return output.string() + ".partial";
}

EpisodeJournal::EpisodeJournal(std::filesystem::path path, nlohmann::json header, bool resume)
    : path_(std::move(path)) {
  if (std::filesystem::exists(path_)) {
    std::ifstream in(path_);
    std::string line;
    std::getline(in, line);
    const nlohmann::json first = nlohmann::json::parse(line, nullptr, false);
    if (first.is_discarded() || !first.contains("header")) {
      throw ConfigErrors({{path_.string(), "not an episode journal of gambench (no header line); move it away"}});
    }
    std::vector<EpisodeRecord> records;
    std::size_t line_number = 1;
    while (std::getline(in, line)) {
      ++line_number;
      const nlohmann::json entry = nlohmann::json::parse(line, nullptr, false);
      // A line cut short by the crash that ended the last run is not an episode.
      if (entry.is_discarded()) {
        std::cerr << path_.string() << ":" << line_number << ": incomplete line skipped\n";
        continue;
      }
      if (entry.contains("episode")) records.push_back(episode_record_from_json(entry.at("episode")));
      if (entry.contains("crashed")) records.push_back(crashed_record(entry.at("crashed")));
    }
    if (!resume) {
      throw ConfigErrors({{path_.string(), "holds " + std::to_string(records.size()) +
                                               " finished episode(s) of an evaluation that did not finish; give "
                                               "--resume to continue it, or remove the file to start over"}});
    }
    if (first.at("header") != header) {
      throw ConfigErrors({{path_.string(), "belongs to another evaluation: " +
                                               first_difference(first.at("header"), header) +
                                               "; remove the file to start over"}});
    }
    finished_ = std::move(records);
  }
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write " + path_.string() + ": " + std::strerror(errno));
  if (finished_.empty() && std::filesystem::file_size(path_) == 0) {
    append_all(fd_, nlohmann::json{{"header", header}}.dump() + "\n", path_, 0);
  }
}

EpisodeJournal::~EpisodeJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void EpisodeJournal::append(const EpisodeRecord& record) {
  // One write of the whole line where it fits: a crash leaves whole lines or a cut last one.
  append_all(fd_, nlohmann::json{{"episode", to_json(record)}}.dump() + "\n", path_, finished_.size() + appended_);
  ++appended_;
}

void EpisodeJournal::prepare_crash_line(WatchedEpisode& episode, const EpisodeSpec& spec,
                                        const std::string& task) const {
  episode.journal_fd = fd_;
  episode.crash_line_head = "{\"crashed\":{\"task\":" + nlohmann::json(task).dump() +
                            ",\"spec\":" + to_json(spec) + ",\"signal\":\"";
  episode.crash_line_middle = "\",\"call\":\"";
  episode.crash_line_tail = "\"}}\n";
}

void EpisodeJournal::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::filesystem::remove(path_);
}

}  // namespace gambench::host
