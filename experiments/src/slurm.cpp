#include "vantage/experiments/slurm.hpp"

#include <boost/dll/runtime_symbol_info.hpp>
#include <filesystem>

#include "vantage/io.hpp"
#include "vantage/version.hpp"

namespace fs = std::filesystem;

namespace vantage::experiments {

std::string writeSlurmScript(const SweepPlan& plan, const std::string& out_dir, int shards, int cpus) {
  ensureDirectory(out_dir + "/slurm");
  std::string path = out_dir + "/slurm/sweep.sbatch";
  const std::string exe = boost::dll::program_location().string();
  const std::string file = fs::absolute(plan.file).string(), dir = fs::absolute(out_dir).string();
  writeFileAtomically(path, [&](std::ostream& o) {
    o << "#!/bin/bash\n"
      << "# Written by vantage " << VANTAGE_VERSION_STRING << " for the sweep '" << plan.name << "' ("
      << plan.runs.size() << " runs in " << shards << " shards).\n"
      << "# Each array task runs one shard into its own SQLite file; `vantage report " << dir << "` merges them.\n"
      << "#SBATCH --job-name=vantage-" << fileSafe(plan.name) << "\n"
      << "#SBATCH --array=0-" << shards - 1 << "\n"
      << "#SBATCH --cpus-per-task=" << cpus << "\n"
      << "#SBATCH --output=" << dir << "/slurm/%A_%a.out\n"
      << "set -euo pipefail\n"
      << "exec \"" << exe << "\" sweep \"" << file << "\" --out \"" << dir << "\" --shard \"${SLURM_ARRAY_TASK_ID}/"
      << shards << "\" --jobs " << cpus << " --quiet\n";
  });
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  return path;
}

}  // namespace vantage::experiments
