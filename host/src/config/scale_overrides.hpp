// What a run changes in an experiment's size from the command line (--smoke, --set,
// seeds, demos, time limits). One value: applied to the loaded experiment once, and
// handed to a child `gambench cell` whole, as JSON, so the child plans the same cells.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "config/experiment.hpp"

namespace gambench::host {

struct ScaleOverrides {
  bool smoke = false;                     // the file's [smoke] scale
  std::vector<std::string> settings;      // key=value for every variant's config
  std::int64_t demos_per_task = 0;        // 0: the file's
  std::vector<std::int64_t> training_seeds, noise_seeds;  // empty: the file's
  std::optional<double> call_seconds, episode_seconds, cell_seconds;  // unset: the file's [limits]

  bool operator==(const ScaleOverrides&) const = default;
  bool empty() const { return *this == ScaleOverrides{}; }
};

// The experiment file at this scale: [smoke] and the settings apply while it loads
// (each variant's config is checked with them), the rest after.
Experiment load_experiment_at_scale(const std::filesystem::path& file, const PluginRegistry& plugins,
                                    const ScaleOverrides& scale);

// The child's channel: JSON text and back. A text that is not an overrides object
// throws ConfigErrors naming `where` (the option it came in).
std::string scale_overrides_json(const ScaleOverrides& scale);
ScaleOverrides parse_scale_overrides(const std::string& text, const std::string& where);

// The overrides as the flags a person would type, for the record of a run's command
// ("--smoke --training-seeds 0,1"); empty for none.
std::string describe_scale(const ScaleOverrides& scale);

}  // namespace gambench::host
