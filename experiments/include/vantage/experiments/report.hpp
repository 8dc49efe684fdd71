#pragma once
// `vantage report DIR`: merges every SQLite file of a sweep, groups runs by their swept values
// (seeds pooled) and writes DIR/report/{summary.md, summary.csv, curves.csv, groups.json}, plots
// and, with --html, report.html. The metrics are the output table's report fields (vantage/outputs.hpp).
#include <string>

namespace vantage {
class PluginRegistry;
}

namespace vantage::experiments {

struct ReportOptions {
  bool plots = true;  ///< the matplotlib figures (python3-matplotlib)
  /// DIR/report/report.html: the tables and interactive curves in one self-contained page,
  /// linking each run's view.html (written where a run lacks one; needs `registry`).
  bool html = false;
  const PluginRegistry* registry = nullptr;
};

/// Returns the Markdown table.
std::string writeReport(const std::string& out_dir, const ReportOptions& options = {});

}  // namespace vantage::experiments
