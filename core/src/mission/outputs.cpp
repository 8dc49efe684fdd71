// Stage 5: the run folder. Every file is written atomically; the scalar fields of summary.json
// and the columns of iterations.csv come from the one table of output fields below.
#include "vantage/outputs.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>

#include "stages.hpp"
#include "vantage/build_info.hpp"
#include "vantage/capture_log.hpp"
#include "vantage/io.hpp"
#include "vantage/version.hpp"

namespace vantage {

namespace {
template <class T>
FieldValue opt(const std::optional<T>& v) {
  return v ? FieldValue(double(*v)) : FieldValue();
}
FieldValue count(std::size_t n) { return static_cast<long long>(n); }
// One part of an optional F-score.
template <class Record>
auto part(std::optional<FScore> Record::*which, double FScore::*what) {
  return [which, what](const Record& r) { return (r.*which) ? FieldValue((*(r.*which)).*what) : FieldValue(); };
}
}  // namespace

const std::vector<OutputField<MissionSummary>>& summaryFields() {
  using S = MissionSummary;
  using F = OutputField<S>;
  static const std::vector<F> fields = {
      {"status", FieldType::Text, "success, failed or interrupted", false, false,
       [](const S& s) { return FieldValue(toString(s.status)); }},
      {"termination", FieldType::Text, "why the loop stopped", false, false,
       [](const S& s) { return FieldValue(toString(s.termination)); }},
      {"reason", FieldType::Text, "the failure, or the termination in words", false, false,
       [](const S& s) { return FieldValue(s.reason); }},
      {"mission", FieldType::Text, "mission name", false, false, [](const S& s) { return FieldValue(s.mission); }},
      {"seed", FieldType::Int, "the run's seed", false, false,
       [](const S& s) { return FieldValue(static_cast<long long>(s.seed)); }},
      {"version", FieldType::Text, "Vantage version", false, false,
       [](const S&) { return FieldValue(std::string(VANTAGE_VERSION_STRING)); }},
      {"git", FieldType::Text, "git describe of the build", false, false,
       [](const S&) { return FieldValue(std::string(gitDescribe())); }},
      {"target_cells", FieldType::Int, "map cells in the target volume", false, false,
       [](const S& s) { return count(s.target_cells); }},
      {"unknown_cells_initial", FieldType::Int, "never-observed target cells before the first view", false, false,
       [](const S& s) { return count(s.unknown_cells_initial); }},
      {"unknown_cells_final", FieldType::Int, "never-observed target cells at the end", false, true,
       [](const S& s) { return count(s.unknown_cells_final); }},
      {"views_evaluated", FieldType::Int, "views scored over the mission", false, true,
       [](const S& s) { return count(s.views_evaluated); }},
      {"main_clouds", FieldType::Int, "clouds captured at next best views", false, false,
       [](const S& s) { return count(s.main_clouds); }},
      {"help_clouds", FieldType::Int, "clouds captured on the way", false, false,
       [](const S& s) { return count(s.help_clouds); }},
      {"path_length_m", FieldType::Real, "flown path", false, true,
       [](const S& s) { return FieldValue(s.path_length_m); }},
      {"flight_time_s", FieldType::Real, "flight time", false, true,
       [](const S& s) { return FieldValue(s.flight_time_s); }},
      {"views.fscore_5mm", FieldType::Real,
       "F-score at 5 mm of the main clouds (one per view flown) at their true poses (the estimated ones where the "
       "executor knows none: a real UAV): the headline",
       true, true, part(&S::views_5mm, &FScore::fscore)},
      {"views.precision_5mm", FieldType::Real, "share of their points within 5 mm of a true surface", true, false,
       part(&S::views_5mm, &FScore::precision)},
      {"views.recall_5mm", FieldType::Real, "share of the object's surface within 5 mm of one of their points", true,
       true, part(&S::views_5mm, &FScore::recall)},
      {"views.fscore_10mm", FieldType::Real, "F-score at 10 mm of the main clouds", true, true,
       part(&S::views_10mm, &FScore::fscore)},
      {"views.precision_10mm", FieldType::Real, "precision at 10 mm", true, false,
       part(&S::views_10mm, &FScore::precision)},
      {"views.recall_10mm", FieldType::Real, "recall at 10 mm", true, false, part(&S::views_10mm, &FScore::recall)},
      {"lenient_coverage", FieldType::Real,
       "share of the object's surface within one voxel of a point of any cloud, help clouds too (saturates)", true,
       true, [](const S& s) { return opt(s.lenient_coverage); }},
      {"object_interior_cells", FieldType::Int,
       "target-volume cells wholly inside the solid target, no surface within them (a closed target mesh only)", true,
       false, [](const S& s) { return s.object_interior_cells ? count(*s.object_interior_cells) : FieldValue(); }},
      {"unknown_inside_object_final", FieldType::Int, "of unknown_cells_final, those inside the solid target", true,
       true,
       [](const S& s) { return s.unknown_inside_object_final ? count(*s.unknown_inside_object_final) : FieldValue(); }},
      {"model.fscore_5mm", FieldType::Real, "F-score at 5 mm of the modeller's registered, fused cloud", true, true,
       part(&S::model_5mm, &FScore::fscore)},
      {"model.precision_5mm", FieldType::Real, "its precision at 5 mm", true, false,
       part(&S::model_5mm, &FScore::precision)},
      {"model.recall_5mm", FieldType::Real, "its recall at 5 mm", true, false, part(&S::model_5mm, &FScore::recall)},
      {"model.fscore_10mm", FieldType::Real, "its F-score at 10 mm", true, false,
       part(&S::model_10mm, &FScore::fscore)},
      {"model.precision_10mm", FieldType::Real, "its precision at 10 mm", true, false,
       part(&S::model_10mm, &FScore::precision)},
      {"model.recall_10mm", FieldType::Real, "its recall at 10 mm", true, false, part(&S::model_10mm, &FScore::recall)},
      {"model.accuracy_m", FieldType::Real, "mean distance model -> true surface", true, true,
       [](const S& s) { return opt(s.model_accuracy_m); }},
      {"model.completeness_m", FieldType::Real, "mean distance true surface -> model", true, true,
       [](const S& s) { return opt(s.model_completeness_m); }},
      {"model.chamfer_m", FieldType::Real, "(accuracy + completeness) / 2", true, true,
       [](const S& s) { return opt(s.model_chamfer_m); }},
      {"mesh.fscore_5mm", FieldType::Real,
       "F-score at 5 mm of the modeller's surface mesh (model_mesh.ply), from 100,000 area-uniform samples of it", true,
       true, part(&S::mesh_5mm, &FScore::fscore)},
      {"mesh.precision_5mm", FieldType::Real, "its precision at 5 mm", true, false,
       part(&S::mesh_5mm, &FScore::precision)},
      {"mesh.recall_5mm", FieldType::Real, "its recall at 5 mm", true, false, part(&S::mesh_5mm, &FScore::recall)},
      {"mesh.fscore_10mm", FieldType::Real, "its F-score at 10 mm", true, false, part(&S::mesh_10mm, &FScore::fscore)},
      {"mesh.accuracy_m", FieldType::Real, "mean distance mesh -> true surface", true, true,
       [](const S& s) { return opt(s.mesh_accuracy_m); }},
      {"mesh.completeness_m", FieldType::Real, "mean distance true surface -> mesh", true, true,
       [](const S& s) { return opt(s.mesh_completeness_m); }},
      {"mesh.closed", FieldType::Int, "1 when the mesh is watertight and consistently oriented, 0 when not", false,
       false,
       [](const S& s) { return s.mesh_closed ? FieldValue(static_cast<long long>(*s.mesh_closed)) : FieldValue(); }},
      {"mesh.triangles", FieldType::Int, "triangles of the mesh", false, false,
       [](const S& s) { return s.mesh_triangles ? count(*s.mesh_triangles) : FieldValue(); }},
      {"pose_error.prior_m", FieldType::Real, "mean translation error of the clouds' estimated poses", true, false,
       [](const S& s) { return opt(s.prior_error_m); }},
      {"pose_error.refined_m", FieldType::Real, "mean translation error after registration", true, true,
       [](const S& s) { return opt(s.refined_error_m); }},
      {"pose_error.prior_deg", FieldType::Real, "mean rotation error of the estimated poses", true, false,
       [](const S& s) { return opt(s.prior_error_deg); }},
      {"pose_error.refined_deg", FieldType::Real, "mean rotation error after registration", true, true,
       [](const S& s) { return opt(s.refined_error_deg); }},
      {"pose_error.prior_points_m", FieldType::Real,
       "mean distance of the clouds' points from their true place at the estimated poses (a rotation error "
       "moves a point in proportion to its range)",
       true, false, [](const S& s) { return opt(s.prior_point_error_m); }},
      {"pose_error.refined_points_m", FieldType::Real, "the same at the registered poses", true, true,
       [](const S& s) { return opt(s.refined_point_error_m); }},
      {"wall_time_s.total", FieldType::Real, "wall time of the mission", false, true,
       [](const S& s) { return FieldValue(s.wall_time_s); }},
  };
  return fields;
}

const std::vector<OutputField<IterationRecord>>& iterationFields() {
  using R = IterationRecord;
  using F = OutputField<R>;
  auto bucket = [](int b) { return [b](const R& r) { return count(r.buckets[std::size_t(b)]); }; };
  static const std::vector<F> fields = {
      {"iteration", FieldType::Int, "step", false, false,
       [](const R& r) { return FieldValue(static_cast<long long>(r.iteration)); }},
      {"unknown_before", FieldType::Int, "unknown target cells before the step", false, true,
       [](const R& r) { return count(r.unknown_before); }},
      {"unknown_after", FieldType::Int, "unknown target cells after it", false, true,
       [](const R& r) { return count(r.unknown_after); }},
      {"views_evaluated", FieldType::Int, "views scored (initial + optimizer, rejected excluded)", false, true,
       [](const R& r) { return count(r.views_evaluated); }},
      {"cache_hits", FieldType::Int, "scores the optimizer remembered", false, false,
       [](const R& r) { return count(r.cache_hits); }},
      {"A", FieldType::Int, "Table 5.1 bucket A: score = 0", false, false, bucket(0)},
      {"B", FieldType::Int, "bucket B: (0, 50 %] of the step's maximum", false, false, bucket(1)},
      {"C", FieldType::Int, "bucket C: (50, 75 %]", false, false, bucket(2)},
      {"D", FieldType::Int, "bucket D: (75, 90 %]", false, false, bucket(3)},
      {"E", FieldType::Int, "bucket E: > 90 %", false, false, bucket(4)},
      {"max_score", FieldType::Real, "best score of the step", false, true,
       [](const R& r) { return FieldValue(r.max_score); }},
      {"chosen_score", FieldType::Real, "score of the view flown to", false, false,
       [](const R& r) { return FieldValue(r.chosen_score); }},
      {"x", FieldType::Real, "chosen view, world x (m)", false, false,
       [](const R& r) { return FieldValue(r.chosen.position_m.x()); }},
      {"y", FieldType::Real, "chosen view, world y (m)", false, false,
       [](const R& r) { return FieldValue(r.chosen.position_m.y()); }},
      {"z", FieldType::Real, "chosen view, world z (m)", false, false,
       [](const R& r) { return FieldValue(r.chosen.position_m.z()); }},
      {"yaw_deg", FieldType::Real, "chosen view's yaw", false, false,
       [](const R& r) { return FieldValue(rad2deg(r.chosen.yaw_rad)); }},
      {"tilt_deg", FieldType::Real, "chosen view's camera tilt", false, false,
       [](const R& r) { return FieldValue(rad2deg(r.chosen.tilt_rad)); }},
      {"seed_index", FieldType::Int, "initial view the chosen one grew from", false, false,
       [](const R& r) { return FieldValue(static_cast<long long>(r.seed_index)); }},
      {"outcome", FieldType::Text, "flown, not_flown (min_gain), no_valid_view, plan_failed, aborted, interrupted",
       false, false, [](const R& r) { return FieldValue(r.step_outcome); }},
      {"plan_status", FieldType::Text, "the path planner's status (empty: not planned)", false, false,
       [](const R& r) { return r.plan_status ? FieldValue(std::string(toString(*r.plan_status))) : FieldValue(); }},
      {"path_length_m", FieldType::Real, "flown path of the step", false, true,
       [](const R& r) { return FieldValue(r.path_length_m); }},
      {"flight_time_s", FieldType::Real, "flight time of the step", false, false,
       [](const R& r) { return FieldValue(r.flight_time_s); }},
      {"help_clouds", FieldType::Int, "help clouds of the step", false, false,
       [](const R& r) { return FieldValue(static_cast<long long>(r.help_clouds)); }},
      {"fscore_5mm", FieldType::Real, "F-score at 5 mm of the main clouds so far (true poses)", true, true,
       part(&R::views_5mm, &FScore::fscore)},
      {"recall_5mm", FieldType::Real, "their recall at 5 mm: the object's surface share seen", true, true,
       part(&R::views_5mm, &FScore::recall)},
      {"fscore_10mm", FieldType::Real, "F-score at 10 mm", true, false, part(&R::views_10mm, &FScore::fscore)},
      {"recall_10mm", FieldType::Real, "recall at 10 mm", true, false, part(&R::views_10mm, &FScore::recall)},
      {"lenient_coverage", FieldType::Real, "surface share within one voxel of any cloud so far, help clouds too", true,
       false, [](const R& r) { return opt(r.lenient_coverage); }},
      {"unknown_inside_object", FieldType::Int,
       "of unknown_after, the cells wholly inside the solid target (a closed target mesh only)", true, false,
       [](const R& r) { return r.unknown_inside_object ? count(*r.unknown_inside_object) : FieldValue(); }},
      {"t_score_s", FieldType::Real, "wall time scoring the initial views", false, false,
       [](const R& r) { return FieldValue(r.t_score_s); }},
      {"t_optimize_s", FieldType::Real, "wall time of the optimizer", false, false,
       [](const R& r) { return FieldValue(r.t_optimize_s); }},
      {"t_plan_s", FieldType::Real, "wall time of planning", false, false,
       [](const R& r) { return FieldValue(r.t_plan_s); }},
      {"t_execute_s", FieldType::Real, "wall time of the executor", false, false,
       [](const R& r) { return FieldValue(r.t_execute_s); }},
      {"t_map_s", FieldType::Real, "wall time of the map update", false, false,
       [](const R& r) { return FieldValue(r.t_map_s); }},
      {"optimizer_message", FieldType::Text, "the optimizer's message (e.g. NLopt's status)", false, false,
       [](const R& r) { return FieldValue(r.optimizer_message); }},
  };
  return fields;
}

std::string columnName(const std::string& field) {
  std::string c = field;
  for (auto& ch : c)
    if (ch == '.') ch = '_';
  return c;
}

const char* sqlType(FieldType t) {
  switch (t) {
    case FieldType::Int:
      return "INTEGER";
    case FieldType::Real:
      return "REAL";
    case FieldType::Text:
      return "TEXT";
  }
  return "TEXT";
}

namespace {
template <class Record>
std::string fieldsTable(const std::vector<OutputField<Record>>& fields) {
  std::string t =
      "| field | SQL column | type | needs ground truth | in the report | description |\n|---|---|---|---|---|---|\n";
  for (const auto& f : fields)
    t += "| `" + f.name + "` | `" + columnName(f.name) + "` | " + sqlType(f.type) + " | " +
         (f.ground_truth ? "yes" : "") + " | " + (f.report ? "yes" : "") + " | " + f.doc + " |\n";
  return t;
}
}  // namespace

std::string outputFieldsMarkdown(const std::string& which) {
  return which == "summary" ? fieldsTable(summaryFields()) : fieldsTable(iterationFields());
}

namespace mission {

namespace {

nlohmann::json toJson(const FieldValue& v) {
  if (auto* i = std::get_if<long long>(&v)) return *i;
  if (auto* d = std::get_if<double>(&v)) return *d;
  if (auto* s = std::get_if<std::string>(&v)) return *s;
  return nullptr;
}

// Sets a dotted key ("model.chamfer_m") in `j`.
void setPath(nlohmann::json& j, const std::string& dotted, nlohmann::json value) {
  nlohmann::json* at = &j;
  std::size_t from = 0;
  for (std::size_t dot; (dot = dotted.find('.', from)) != std::string::npos; from = dot + 1)
    at = &(*at)[dotted.substr(from, dot - from)];
  (*at)[dotted.substr(from)] = std::move(value);
}

template <class Record>
nlohmann::json recordJson(const std::vector<OutputField<Record>>& fields, const Record& r, bool ground_truth) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : fields)
    if (ground_truth || !f.ground_truth) setPath(j, f.name, toJson(f.get(r)));
  return j;
}

std::string csvCell(const FieldValue& v) {
  std::ostringstream o;
  o << std::setprecision(9);
  if (auto* i = std::get_if<long long>(&v))
    o << *i;
  else if (auto* d = std::get_if<double>(&v))
    o << *d;
  else if (auto* s = std::get_if<std::string>(&v)) {
    o << '"';
    for (char c : *s) o << (c == '"' ? "\"\"" : std::string(1, c));
    o << '"';
  }
  return o.str();
}

}  // namespace

void writeResolvedConfig(const std::string& dir, const MissionConfig& cfg) {
  writeFileAtomically(dir + "/config.resolved.yaml", [&](std::ostream& o) {
    YAML::Emitter e;
    e << cfg.resolved();
    o << "# resolved by vantage " << VANTAGE_VERSION_STRING << " (" << gitDescribe() << ")\n" << e.c_str() << "\n";
  });
}

void writeCaptures(const std::string& dir, const std::vector<Capture>& captures,
                   const std::vector<std::optional<Pose>>& true_poses) {
  writeCaptureLog(dir, captures, true_poses);
}

void writeViews(const std::string& dir, const std::vector<ViewRow>& rows) {
  writeFileAtomically(dir + "/views.csv", [&](std::ostream& o) {
    o << "iteration,x,y,z,yaw,tilt,score,kind,seed_index\n" << std::setprecision(9);
    for (const auto& r : rows)
      o << r.iteration << ',' << r.v.view.position_m.x() << ',' << r.v.view.position_m.y() << ','
        << r.v.view.position_m.z() << ',' << r.v.view.yaw_rad << ',' << r.v.view.tilt_rad << ',' << r.v.score << ','
        << toString(r.v.kind) << ',' << r.v.seed_index << '\n';
  });
}

void writeIterations(const std::string& dir, const std::vector<IterationRecord>& rows) {
  writeFileAtomically(dir + "/iterations.csv", [&](std::ostream& o) {
    const auto& fields = iterationFields();
    for (std::size_t i = 0; i < fields.size(); ++i) o << (i ? "," : "") << fields[i].name;
    o << '\n';
    for (const auto& r : rows) {
      for (std::size_t i = 0; i < fields.size(); ++i) o << (i ? "," : "") << csvCell(fields[i].get(r));
      o << '\n';
    }
  });
}

void writeSummary(const std::string& dir, const MissionSummary& s) {
  const nlohmann::json j = summaryJson(s);
  writeFileAtomically(dir + "/summary.json", [&](std::ostream& o) { o << std::setw(2) << j << "\n"; });
}

}  // namespace mission

nlohmann::json summaryJson(const MissionSummary& s) {
  const bool gt = s.no_ground_truth.empty();
  nlohmann::json j = mission::recordJson(summaryFields(), s, gt);
  j["ground_truth"] =
      gt ? nlohmann::json{{"available", true}} : nlohmann::json{{"available", false}, {"why", s.no_ground_truth}};
  j["plugins"] = nlohmann::json::object();
  for (const auto& [role, type] : s.plugins) j["plugins"][role] = type;
  nlohmann::json regs = nlohmann::json::array();
  for (const auto& r : s.registrations) {
    nlohmann::json e{{"cloud", r.cloud}, {"kind", toString(r.kind)}, {"converged", r.converged}};
    if (r.prior_error_m) {
      e["prior_error_m"] = *r.prior_error_m;
      e["refined_error_m"] = *r.refined_error_m;
      e["prior_error_deg"] = *r.prior_error_deg;
      e["refined_error_deg"] = *r.refined_error_deg;
      e["prior_point_error_m"] = *r.prior_point_error_m;
      e["refined_point_error_m"] = *r.refined_point_error_m;
    }
    regs.push_back(e);
  }
  j["registration"] = regs;
  for (const auto& [stage, sec] : s.stage_seconds) j["wall_time_s"][stage] = sec;
  nlohmann::json its = nlohmann::json::array();
  for (const auto& it : s.iterations) its.push_back(mission::recordJson(iterationFields(), it, gt));
  j["iterations"] = its;
  return j;
}

}  // namespace vantage
