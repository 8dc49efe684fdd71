#pragma once
// A sweep as a SLURM job array: one task per shard, each into its own SQLite file.
#include <string>

#include "vantage/experiments/sweep_plan.hpp"

namespace vantage::experiments {

/// Writes out_dir/slurm/sweep.sbatch and returns its path.
std::string writeSlurmScript(const SweepPlan& plan, const std::string& out_dir, int shards, int cpus_per_task);

}  // namespace vantage::experiments
