#include "pipeline/object_counts.hpp"

#include <set>

#include "config/config_loader.hpp"
#include "evaluation/rollout.hpp"

namespace gambench::host {

void check_object_counts(const Experiment& experiment, const PluginRegistry& plugins) {
  std::vector<ExperimentSuite> suites = experiment.suites;
  if (suites.empty()) suites.push_back({"", "", experiment.tasks});
  std::vector<ConfigDiagnostic> problems;
  for (const auto& suite : suites) {
    std::string counts;
    std::set<std::size_t> distinct;
    for (const auto& name : suite.tasks) {
      std::size_t objects = 0;
      try {
        objects = make_task(plugins, name, {})->info().observation.objects.size();
      } catch (const std::exception&) {
        continue;
      }
      distinct.insert(objects);
      counts += (counts.empty() ? "" : ", ") + name + " " + std::to_string(objects);
    }
    if (distinct.size() > 1) {
      problems.push_back({experiment.source.string(),
                          "the tasks of " + (suite.id.empty() ? std::string("the experiment") : "suite '" + suite.id + "'") +
                              " observe different numbers of objects (" + counts +
                              "); one policy trains on them all and needs the same number in each"});
    }
  }
  if (!problems.empty()) throw ConfigErrors(std::move(problems));
}

}  // namespace gambench::host
