// What the representation analyses read: at every replan of evaluation episodes, the
// policy's embedding (its planner's h_intent for GAM) and the actions it then
// executed, with the chunk's SAF canonical shape, written to one HDF5 file.
//
// The file (chunks.h5), N chunks of L executed waypoints and D embedding dims:
//   /embedding        float32 (N, D)
//   /executed         float64 (N, L, 7)  x, y, z, rx, ry, rz, gripper
//   /canonical        float64 (N, L, 7)  SAF of each executed chunk (attribute saf_axes)
//   /task_index       int64 (N)          into the attribute `tasks` (a JSON list)
//   /grid_index, /noise_seed, /replan, /step, /episode_success   int64 (N)
//   attributes: policy, checkpoint, tasks, grids (JSON: each task's grid parameters),
//   chunk_length, saf_axes, short_chunks_dropped, git_commit
// Chunks cut short by the episode's end are dropped (counted), so every row has L.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "evaluation/evaluation.hpp"
#include "process/saf_tool_runner.hpp"

namespace gambench::host {

struct ChunkRecord {
  std::string task;
  std::uint32_t grid_index = 0;
  std::int64_t noise_seed = 0;
  int replan = 0;  // which act() call of the episode
  int step = 0;    // the episode's step count when it was called
  bool episode_success = false;
  std::vector<float> embedding;
  std::vector<Waypoint7> executed;
};

struct ChunkRecordSet {
  std::vector<ChunkRecord> chunks;  // every one of the same executed length
  std::size_t short_chunks_dropped = 0;
  std::vector<EpisodeRecord> episodes;
};

// Evaluates `policy` on the request and records every chunk. Throws std::runtime_error
// naming the policy when it exposes no embedding.
ChunkRecordSet record_chunks(const PluginRegistry& plugins, Policy& policy, const std::string& policy_name,
                             const EvaluationRequest& request,
                             const std::function<void(const EpisodeRecord&, std::size_t, std::size_t)>& on_episode);

struct ChunkFileInfo {
  std::string policy, checkpoint, saf_axes, git_commit;
  std::string grids_json;  // each task's grid: index -> parameters
};

// Each task's evaluation grid as JSON: {task: [{index, parameters: {name: value}}]}.
std::string task_grids_json(const PluginRegistry& plugins, const std::vector<std::string>& tasks,
                            const std::vector<std::string>& task_overrides);

// Writes `path` atomically: the records, their canonical shapes (SAF by the tool), and `info`.
void write_chunk_file(const std::filesystem::path& path, const ChunkRecordSet& records, const ChunkFileInfo& info);

}  // namespace gambench::host
