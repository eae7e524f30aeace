#include "evaluation/chunk_records.hpp"

#include <H5Cpp.h>
#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

#include "files/hdf5_write.hpp"

namespace gambench::host {
namespace fs = std::filesystem;

namespace {

struct Pending {
  std::size_t episode = 0;
  ChunkRecord record;
};

}  // namespace

ChunkRecordSet record_chunks(const PluginRegistry& plugins, Policy& policy, const std::string& policy_name,
                             const EvaluationRequest& request,
                             const std::function<void(const EpisodeRecord&, std::size_t, std::size_t)>& on_episode) {
  std::vector<Pending> pending;
  const EvaluationStepObserver on_step = [&](std::size_t episode, const EpisodeSpec& spec, const PolicyStep& step) {
    if (step.chunk_index == 0) {
      Pending chunk;
      chunk.episode = episode;
      chunk.record.grid_index = spec.index;
      chunk.record.noise_seed = static_cast<std::int64_t>(spec.seed);
      chunk.record.replan = step.replan;
      chunk.record.step = step.step;
      // act() has returned this chunk: the embedding is the one that produced it.
      chunk.record.embedding = policy.embedding();
      pending.push_back(std::move(chunk));
    }
    const Action& a = *step.action;
    pending.back().record.executed.push_back(
        {a.position[0], a.position[1], a.position[2], a.rotation[0], a.rotation[1], a.rotation[2], a.gripper});
  };
  ChunkRecordSet set;
  set.episodes = evaluate_policy(plugins, policy, request, on_episode, on_step);
  // Checked here, not in the observer: an exception there would only fail its episode.
  if (std::any_of(pending.begin(), pending.end(), [](const Pending& p) { return p.record.embedding.empty(); })) {
    throw std::runtime_error("policy '" + policy_name +
                             "' exposes no embedding (its Policy::embedding() was empty after act()): there is "
                             "nothing to analyse");
  }
  // The executed length most chunks have (the policy's execute_steps); shorter ones were
  // cut by the episode's end.
  std::map<std::size_t, std::size_t> lengths;
  for (const auto& p : pending) ++lengths[p.record.executed.size()];
  const std::size_t length =
      lengths.empty() ? 0
                      : std::max_element(lengths.begin(), lengths.end(), [](const auto& a, const auto& b) {
                          return a.second < b.second;
                        })->first;
  for (auto& p : pending) {
    if (p.record.executed.size() != length) {
      ++set.short_chunks_dropped;
      continue;
    }
    const EpisodeRecord& episode = set.episodes.at(p.episode);
    p.record.task = episode.task;
    p.record.episode_success = episode.outcome.success;
    set.chunks.push_back(std::move(p.record));
  }
  return set;
}

std::string task_grids_json(const PluginRegistry& plugins, const std::vector<std::string>& tasks,
                            const std::vector<std::string>& task_overrides) {
  nlohmann::json grids = nlohmann::json::object();
  for (const auto& name : tasks) {
    auto task = make_task(plugins, name, task_overrides);
    nlohmann::json grid = nlohmann::json::array();
    for (const EpisodeSpec& spec : task->episodes()) {
      nlohmann::json parameters = nlohmann::json::object();
      for (const auto& p : spec.parameters) parameters[p.name] = p.value;
      grid.push_back({{"index", spec.index}, {"parameters", parameters}});
    }
    grids[name] = grid;
  }
  return grids.dump();
}

void write_chunk_file(const fs::path& path, const ChunkRecordSet& records, const ChunkFileInfo& info) {
  if (records.chunks.empty()) throw std::runtime_error(path.string() + ": no chunks to write");
  const std::size_t n = records.chunks.size(), dims = records.chunks[0].embedding.size(),
                    length = records.chunks[0].executed.size();
  std::vector<std::string> tasks;
  std::vector<float> embedding;
  std::vector<double> executed;
  std::vector<std::int64_t> task_index, grid_index, noise_seed, replan, step, success;
  std::vector<Waypoint7> all_waypoints;
  for (const auto& c : records.chunks) {
    if (c.embedding.size() != dims) {
      throw std::runtime_error(path.string() + ": embeddings of " + std::to_string(dims) + " and " +
                               std::to_string(c.embedding.size()) + " dimensions");
    }
    auto found = std::find(tasks.begin(), tasks.end(), c.task);
    if (found == tasks.end()) found = tasks.insert(tasks.end(), c.task);
    task_index.push_back(found - tasks.begin());
    grid_index.push_back(c.grid_index);
    noise_seed.push_back(c.noise_seed);
    replan.push_back(c.replan);
    step.push_back(c.step);
    success.push_back(c.episode_success);
    embedding.insert(embedding.end(), c.embedding.begin(), c.embedding.end());
    for (const auto& w : c.executed) {
      executed.insert(executed.end(), w.begin(), w.end());
      all_waypoints.push_back(w);
    }
  }
  const fs::path scratch = path.parent_path().empty() ? fs::current_path() : path.parent_path();
  std::vector<double> canonical;
  for (const auto& w : canonical_shapes(all_waypoints, length, info.saf_axes, scratch)) {
    canonical.insert(canonical.end(), w.begin(), w.end());
  }
  hdf5::write_file(path, [&](H5::H5File& file) {
    // Kept in the results folder (the analyses re-draw from it): compressed.
    constexpr auto kept = hdf5::Storage::compressed;
    hdf5::write_dataset(file, "embedding", {n, dims}, embedding.data(), H5::PredType::NATIVE_FLOAT,
                        H5::PredType::IEEE_F32LE, kept);
    hdf5::write_dataset(file, "executed", {n, length, 7}, executed.data(), H5::PredType::NATIVE_DOUBLE,
                        H5::PredType::IEEE_F64LE, kept);
    hdf5::write_dataset(file, "canonical", {n, length, 7}, canonical.data(), H5::PredType::NATIVE_DOUBLE,
                        H5::PredType::IEEE_F64LE, kept);
    for (const auto& [name, values] : {std::pair{"task_index", &task_index}, {"grid_index", &grid_index},
                                       {"noise_seed", &noise_seed}, {"replan", &replan}, {"step", &step},
                                       {"episode_success", &success}}) {
      hdf5::write_dataset(file, name, {n}, values->data(), H5::PredType::NATIVE_INT64, H5::PredType::STD_I64LE, kept);
    }
    hdf5::write_string_attribute(file, "policy", info.policy);
    hdf5::write_string_attribute(file, "checkpoint", info.checkpoint);
    hdf5::write_string_attribute(file, "tasks", nlohmann::json(tasks).dump());
    hdf5::write_string_attribute(file, "grids", info.grids_json);
    hdf5::write_string_attribute(file, "saf_axes", info.saf_axes);
    hdf5::write_string_attribute(file, "git_commit", info.git_commit);
    hdf5::write_integer_attribute(file, "chunk_length", static_cast<std::int64_t>(length));
    hdf5::write_integer_attribute(file, "short_chunks_dropped", static_cast<std::int64_t>(records.short_chunks_dropped));
  });
}

}  // namespace gambench::host
