#pragma once
// The one table of output fields. Each field is named once here, with its type and how to read it
// from the mission's records; summary.json, iterations.csv, the sweep database's columns and the
// report are all generated from these tables, so a renamed field is renamed everywhere, and a
// field a summary lacks is an error where it is read (never a silent default).
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <variant>
#include <vector>

#include "vantage/mission.hpp"

namespace vantage {

enum class FieldType { Int, Real, Text };
/// std::monostate: not measured (null in JSON, empty in CSV, NULL in SQL).
using FieldValue = std::variant<std::monostate, long long, double, std::string>;

template <class Record>
struct OutputField {
  std::string name;  ///< summary.json key; dots nest ("model.chamfer_m"); the SQL column is columnName(name)
  FieldType type;
  std::string doc;
  /// Needs a ground truth: left out of summary.json when the mission has none.
  bool ground_truth = false;
  /// A metric the sweep report aggregates (mean, sd, 95 % CI over seeds).
  bool report = false;
  std::function<FieldValue(const Record&)> get;
};

/// Scalar fields of summary.json (the nested parts — plugins, registration, wall_time_s by stage,
/// iterations — are written beside them) and the sweep database's `runs` columns.
const std::vector<OutputField<MissionSummary>>& summaryFields();
/// Columns of iterations.csv, entries of summary.json's `iterations`, the `iterations` table.
const std::vector<OutputField<IterationRecord>>& iterationFields();

/// summary.json's content (also a mission in progress: the iterations so far).
nlohmann::json summaryJson(const MissionSummary& summary);

/// "model.chamfer_m" -> "model_chamfer_m".
std::string columnName(const std::string& field);
/// "INTEGER", "REAL", "TEXT".
const char* sqlType(FieldType type);

/// The fields of summary.json (`which` = "summary") or iterations.csv ("iterations") as a
/// Markdown table: name, SQL column, type, ground truth, report, description.
std::string outputFieldsMarkdown(const std::string& which);

}  // namespace vantage
