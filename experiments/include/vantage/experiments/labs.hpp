#pragma once
// The teaching labs' checkers (`vantage lab check N`, docs/labs/): each lab's checks load the
// student's plugin from their build folder, run it on hand-made maps whose answers were computed
// by hand, compare it with the shipped plugins and fly short missions, and say in words what is
// wrong.
#include <string>
#include <vector>

namespace vantage::experiments {

struct LabInfo {
  int number = 0;
  std::string title;
  std::string folder;   ///< under docs/labs/
  std::string plugins;  ///< what the student builds, e.g. "scorers lab_unknown_count, lab_entropy"
};
/// The labs that have a checker, in order.
const std::vector<LabInfo>& labs();

struct LabCheck {
  std::string name;  ///< what is checked, in a line
  bool passed = false;
  std::string detail;  ///< what was expected and what came out; a hint where it failed
};

struct LabResult {
  LabInfo lab;
  std::string plugin_dir;  ///< where the student's plugins (lab 2: the sweep and answers) were looked for
  std::vector<LabCheck> checks;
  int passed() const;
  bool ok() const { return passed() == int(checks.size()); }
};

/// Grades lab `number` with the plugins built in `dir` (a lab build folder holding plugins/, or
/// the plugin folder itself; "" = build), or for the experiment lab 2 the lab folder holding
/// results/lab2 and answers.yaml ("" = .). `work_dir` receives the missions the checks fly
/// (viewable with `vantage view`); "" = `dir`/check. Throws ConfigError for an unknown lab or a
/// missing folder.
LabResult checkLab(int number, const std::string& dir, const std::string& work_dir = "");

/// The report a student reads: one line per check, the details of the failed ones, a total.
std::string toText(const LabResult& result);

}  // namespace vantage::experiments
