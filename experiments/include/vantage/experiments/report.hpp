#pragma once
// `vantage report DIR`: merges every SQLite file of a sweep, groups runs by their swept values
// (seeds pooled) and writes DIR/report/{summary.md, summary.csv, curves.csv, groups.json} and
// plots. The metrics are the output table's report fields (vantage/outputs.hpp).
#include <string>

namespace vantage::experiments {

/// Returns the Markdown table.
std::string writeReport(const std::string& out_dir, bool plots);

}  // namespace vantage::experiments
