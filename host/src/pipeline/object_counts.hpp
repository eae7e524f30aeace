// A policy trains on one suite's tasks (or every task of an experiment without suites)
// from one observation layout: every task it trains on must observe the same number of
// objects. Checked before any demonstration is collected, not found by each cell.
#pragma once

#include "config/experiment.hpp"
#include "plugin_loading/plugin_registry.hpp"

namespace gambench::host {

// Throws ConfigErrors naming the experiment file, the suite and each task's count when
// the tasks of a suite observe different numbers of objects. A task that cannot be
// created is left to the command that needs it, which reports why.
void check_object_counts(const Experiment& experiment, const PluginRegistry& plugins);

}  // namespace gambench::host
