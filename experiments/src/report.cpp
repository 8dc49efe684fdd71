#include "vantage/experiments/report.hpp"

#include <spdlog/spdlog.h>
#include <sqlite3.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vantage/errors.hpp"
#include "vantage/experiments/viewer.hpp"
#include "vantage/io.hpp"
#include "vantage/outputs.hpp"

namespace fs = std::filesystem;

namespace vantage::experiments {

namespace {

struct RunRow {
  std::string id, group;
  std::map<std::string, double> metrics;                 // NaN where not measured (no ground truth) or not recorded
  const std::vector<std::string>* unrecorded = nullptr;  // report columns its database lacks
  std::vector<std::array<double, 4>> curve;              // per view: unknown_after, recall_5mm, cumulative path, views
};

// The metrics of the report: the output table's report fields (by column), then recall_5mm_auc.
std::vector<std::string> reportColumns() {
  std::vector<std::string> c;
  for (const auto& f : summaryFields())
    if (f.report) c.push_back(columnName(f.name));
  return c;
}

// Student's t quantile t_{0.975, df} for the 95 % confidence interval of a mean.
double t975(int df) {
  static const double t[] = {0,     12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                             2.201, 2.179,  2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080,
                             2.074, 2.069,  2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  return df <= 0 ? 0.0 : df <= 30 ? t[df] : 1.96;
}

struct Stat {
  double mean = 0, sd = 0, ci = 0;
  int n = 0;
};
Stat stat(const std::vector<double>& v) {
  Stat s;
  s.n = int(v.size());
  if (!s.n) return s;
  for (double x : v) s.mean += x;
  s.mean /= s.n;
  if (s.n > 1) {
    for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(s.sd / (s.n - 1));
    s.ci = t975(s.n - 1) * s.sd / std::sqrt(double(s.n));
  }
  return s;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, std::abs(v) >= 100 ? "%.1f" : "%.4g", v);
  return b;
}

// The columns of `table` (none where there is no such table).
std::vector<std::string> columnsOf(sqlite3* db, const std::string& table) {
  std::vector<std::string> have;
  sqlite3_stmt* st = nullptr;
  const std::string sql = "SELECT name FROM pragma_table_info('" + table + "')";
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK)
    while (sqlite3_step(st) == SQLITE_ROW) have.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)));
  sqlite3_finalize(st);
  return have;
}

// Reads one database's successful runs into `runs`. A report metric its runs table lacks (a
// database written before the metric existed) reads as not recorded, listed in `unrecorded`, so
// adding a metric leaves every earlier sweep reportable; a table or column every version has
// that is missing means it is no sweep database, and it is refused.
void readDatabase(const std::string& path, std::map<std::string, RunRow>& runs, std::vector<std::string>& axes,
                  std::vector<std::string>& unrecorded) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
    throw IoError("cannot open database '" + path + "'");
  sqlite3_busy_timeout(db, 10000);
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db, "SELECT value FROM sweep WHERE key = 'axes'", -1, &st, nullptr) == SQLITE_OK &&
      sqlite3_step(st) == SQLITE_ROW)
    for (const auto& a : nlohmann::json::parse(reinterpret_cast<const char*>(sqlite3_column_text(st, 0))))
      if (std::find(axes.begin(), axes.end(), a.get<std::string>()) == axes.end()) axes.push_back(a.get<std::string>());
  sqlite3_finalize(st);
  const auto refuse = [&](const std::string& why) {
    const std::string error = sqlite3_errmsg(db);
    sqlite3_close(db);
    throw IoError("'" + path + "' is not a sweep database: " + why +
                  " (a sweep's results.sqlite or shards/*.sqlite; its columns are listed by `vantage describe "
                  "summary|iterations`)" +
                  (error == "not an error" ? std::string() : "; SQLite says: " + error));
  };
  // SQLite reads a double-quoted name that is no column as a string literal: a missing column
  // would report zeros. The columns are checked first.
  const auto lacking = [&](const std::string& table, const std::vector<std::string>& need) {
    const std::vector<std::string> have = columnsOf(db, table);
    if (have.empty()) return std::string("no ") + table + " table";
    std::string missing;
    for (const auto& c : need)
      if (std::find(have.begin(), have.end(), c) == have.end()) missing += (missing.empty() ? "" : ", ") + c;
    return missing.empty() ? missing : "its " + table + " table lacks " + missing;
  };
  for (const auto& [table, need] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"runs", {"run_id", "params", "status"}},
           {"iterations", {"run_id", "iteration", "unknown_after", "path_length_m"}}})
    if (const std::string missing = lacking(table, need); !missing.empty()) refuse(missing);
  const std::vector<std::string> cols = reportColumns(), have = columnsOf(db, "runs");
  unrecorded.clear();
  std::string sql = "SELECT run_id, params";
  for (const auto& c : cols) {
    const bool recorded = std::find(have.begin(), have.end(), c) != have.end();
    if (!recorded) unrecorded.push_back(c);
    sql += recorded ? ", \"" + c + "\"" : ", NULL";
  }
  sql += " FROM runs WHERE status = 'success'";
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) refuse("its runs cannot be read");
  while (sqlite3_step(st) == SQLITE_ROW) {
    RunRow r;
    r.id = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    r.group = reinterpret_cast<const char*>(sqlite3_column_text(st, 1));
    r.unrecorded = &unrecorded;
    for (std::size_t c = 0; c < cols.size(); ++c)
      r.metrics[cols[c]] =
          sqlite3_column_type(st, int(c) + 2) == SQLITE_NULL ? std::nan("") : sqlite3_column_double(st, int(c) + 2);
    runs[r.id] = r;  // a run recorded in two files (a rerun shard) counts once
  }
  sqlite3_finalize(st);
  const std::vector<std::string> steps = columnsOf(db, "iterations");
  const bool has_recall = std::find(steps.begin(), steps.end(), "recall_5mm") != steps.end();
  if (!has_recall) unrecorded.push_back("recall_5mm_auc");
  const std::string curve_sql = std::string("SELECT i.run_id, i.unknown_after, ") +
                                (has_recall ? "i.recall_5mm" : "NULL") +
                                ", i.path_length_m FROM iterations i JOIN runs r ON r.run_id = i.run_id WHERE "
                                "r.status = 'success' ORDER BY i.run_id, i.iteration";
  if (sqlite3_prepare_v2(db, curve_sql.c_str(), -1, &st, nullptr) != SQLITE_OK) refuse("its iterations cannot be read");
  std::map<std::string, double> travelled;
  std::map<std::string, std::vector<std::array<double, 4>>> curves;
  while (sqlite3_step(st) == SQLITE_ROW) {
    const std::string id = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    travelled[id] += sqlite3_column_double(st, 3);
    auto& c = curves[id];
    const double recall = sqlite3_column_type(st, 2) == SQLITE_NULL ? std::nan("") : sqlite3_column_double(st, 2);
    c.push_back({sqlite3_column_double(st, 1), recall, travelled[id], double(c.size() + 1)});
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  for (auto& [id, c] : curves)
    if (runs.count(id)) runs[id].curve = c;
}

}  // namespace

namespace {

// report.html: the tables and curves of the sweep as one self-contained page (no network), each
// run linked to its view.html, written here where a run folder lacks one.
void writeHtml(const std::string& dir, const std::vector<std::string>& axes, const std::vector<std::string>& metrics,
               nlohmann::json groups, std::size_t runs, const PluginRegistry* registry) {
  const fs::path html = sharedFile("viewer/report.html");
  if (html.empty())
    throw IoError("the report page's template (share/vantage/viewer/report.html) is missing next to vantage");
  std::size_t written = 0, total = 0, failed = 0;
  for (auto& g : groups) {
    nlohmann::json members = nlohmann::json::array();
    for (const auto& id : g["members"]) {
      ++total;
      const fs::path run = fs::path(dir) / "runs" / id.get<std::string>();
      bool has_view = fs::is_regular_file(run / "view.html");
      if (!has_view && registry && fs::is_regular_file(run / "summary.json")) {
        try {
          writeView(run.string(), *registry, {});
          has_view = true;
          ++written;
        } catch (const Error& e) {
          ++failed;
          spdlog::warn("report: no view.html for run {}: {}", id.get<std::string>(), e.what());
        }
      }
      members.push_back({{"id", id}, {"view", has_view ? "../runs/" + id.get<std::string>() + "/view.html" : ""}});
      if (total % 10 == 0) spdlog::info("report: run pages {}/{}", total, std::size_t(runs));
    }
    g["members"] = members;
  }
  if (written)
    spdlog::info("report: wrote view.html for {} run(s){}", written,
                 failed ? " (" + std::to_string(failed) + " could not be drawn)" : std::string());
  nlohmann::json data{{"runs", runs}, {"axes", axes}, {"metrics", metrics}, {"groups", groups}};
  std::string page = readFile(html);
  embedJson(page, "VANTAGE_DATA", data);
  writeFileAtomically(dir + "/report/report.html", [&](std::ostream& o) { o << page; });
}

}  // namespace

std::string writeReport(const std::string& dir, const ReportOptions& options) {
  std::vector<std::string> files;
  for (const std::string sub : {"", "/shards"}) {
    std::error_code ec;
    if (!fs::is_directory(dir + sub, ec)) continue;
    for (const auto& e : fs::directory_iterator(dir + sub))
      if (e.path().extension() == ".sqlite") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw IoError("'" + dir + "' holds no sweep database (results.sqlite or shards/*.sqlite)");
  std::map<std::string, RunRow> runs;
  std::vector<std::string> axes;
  std::vector<std::vector<std::string>> unrecorded(files.size());  // each file's; its runs point here
  std::string unrecorded_note;                                     // for summary.md
  for (std::size_t k = 0; k < files.size(); ++k) {
    readDatabase(files[k], runs, axes, unrecorded[k]);
    if (unrecorded[k].empty()) continue;
    std::string list;
    for (const auto& c : unrecorded[k]) list += (list.empty() ? "" : ", ") + c;
    spdlog::warn(
        "report: '{}' was written by an earlier Vantage version and records no {}: those cells read "
        "'not recorded' (rerun the sweep with --rerun-changed to fill them)",
        files[k], list);
    unrecorded_note += "- `" + fs::path(files[k]).lexically_relative(dir).string() + "` records no " + list + "\n";
  }
  if (runs.empty()) throw IoError("'" + dir + "': no successful run recorded yet");

  // Groups: the swept values without the seed.
  std::map<std::string, std::vector<const RunRow*>> groups;
  for (const auto& [id, r] : runs) groups[r.group].push_back(&r);
  std::vector<std::string> metrics = reportColumns();
  metrics.push_back("recall_5mm_auc");
  std::ostringstream md, csv, curves;
  csv.precision(12);
  curves.precision(12);
  md << "| ";
  csv << "group";
  for (const auto& a : axes) md << a << " | ", csv << ',' << a;
  md << "runs | ";
  csv << ",runs";
  for (const auto& m : metrics)
    md << m << " (mean ± sd [95% CI]) | ", csv << ',' << m << "_mean," << m << "_sd," << m << "_ci95";
  md << "\n|";
  for (std::size_t i = 0; i < axes.size() + 1 + metrics.size(); ++i) md << "---|";
  md << "\n";
  csv << "\n";
  curves << "group,view,unknown_mean,unknown_sd,recall_5mm_mean,recall_5mm_sd,path_mean,runs\n";
  // The same numbers for report.html (--html): one entry per group.
  nlohmann::json page_groups = nlohmann::json::array();
  int g = 0;
  for (const auto& [key, members] : groups) {
    const nlohmann::json params = nlohmann::json::parse(key);
    const std::string label = "g" + std::to_string(g++);
    nlohmann::json pg{{"label", label},
                      {"params", params},
                      {"runs", members.size()},
                      {"cells", nlohmann::json::array()},
                      {"curve", nlohmann::json::array()},
                      {"members", nlohmann::json::array()}};
    md << "| ";
    csv << label;
    for (const auto& a : axes) {
      const std::string v = params.contains(a) ? params[a].get<std::string>() : "";
      md << v << " | ", csv << ',' << '"' << v << '"';
      pg["cells"].push_back(v);
    }
    md << members.size() << " | ";
    csv << ',' << members.size();
    for (const auto& m : metrics) {
      std::vector<double> v;
      for (const RunRow* r : members) {
        if (m == "recall_5mm_auc") {
          // Area under recall-vs-views, normalised by the views: the mean recall over them.
          double a = 0;
          bool measured = !r->curve.empty();
          for (const auto& c : r->curve) measured = measured && !std::isnan(c[1]), a += c[1];
          if (measured) v.push_back(a / double(r->curve.size()));
        } else if (!std::isnan(r->metrics.at(m))) {
          v.push_back(r->metrics.at(m));
        }
      }
      const Stat s = stat(v);
      const auto recorded = std::size_t(std::count_if(members.begin(), members.end(), [&](const RunRow* r) {
        return std::find(r->unrecorded->begin(), r->unrecorded->end(), m) == r->unrecorded->end();
      }));
      // One cell text for summary.md and report.html.
      std::string cell =
          recorded == 0 ? "not recorded"  // by the databases of this group's runs (an earlier version)
          : s.n == 0    ? "n/a"           // not measured (no ground truth)
                     : fmt(s.mean) + " ± " + fmt(s.sd) + " [" + fmt(s.mean - s.ci) + ", " + fmt(s.mean + s.ci) + "]";
      if (recorded > 0 && recorded < members.size())  // shards of two versions: say over how many
        cell += " (recorded by " + std::to_string(recorded) + " of " + std::to_string(members.size()) + " runs)";
      md << cell << " | ";
      pg["cells"].push_back(cell);
      if (s.n == 0) {
        csv << ",,,";
        continue;
      }
      csv << ',' << s.mean << ',' << s.sd << ',' << s.ci;
    }
    md << "\n";
    csv << "\n";
    std::size_t views = 0;
    for (const RunRow* r : members) views = std::max(views, r->curve.size());
    for (std::size_t k = 0; k < views; ++k) {
      std::vector<double> unk, cov, path;
      for (const RunRow* r : members)
        if (k < r->curve.size()) {
          unk.push_back(r->curve[k][0]);
          path.push_back(r->curve[k][2]);
          if (!std::isnan(r->curve[k][1])) cov.push_back(r->curve[k][1]);
        }
      const Stat su = stat(unk), sc = stat(cov), sp = stat(path);
      curves << label << ',' << k + 1 << ',' << su.mean << ',' << su.sd << ',';
      if (sc.n)
        curves << sc.mean << ',' << sc.sd;
      else
        curves << ',';  // empty: no recall measured or recorded is not a recall of 0
      curves << ',' << sp.mean << ',' << su.n << '\n';
      pg["curve"].push_back({{"view", k + 1},
                             {"unknown", {su.mean, su.sd}},
                             {"recall_5mm", sc.n ? nlohmann::json{sc.mean, sc.sd} : nlohmann::json()},
                             {"path_m", sp.mean},
                             {"runs", su.n}});
    }
    for (const RunRow* r : members) pg["members"].push_back(r->id);
    page_groups.push_back(std::move(pg));
  }
  const std::string out = dir + "/report";
  ensureDirectory(out);
  std::string table = md.str();
  writeFileAtomically(out + "/summary.md", [&](std::ostream& o) {
    o << "# Sweep report\n\n"
      << runs.size() << " successful runs from " << files.size()
      << " database(s), grouped by their swept values (seeds pooled). Headline: the main clouds' F-score "
         "and recall at 5 mm (views_fscore_5mm, views_recall_5mm); lenient_coverage (any cloud within a voxel) "
         "saturates. recall_5mm_auc: the mean recall at 5 mm over the views flown (the area under "
         "recall-vs-views, normalised).\n\n"
      << table
      << (unrecorded_note.empty()
              ? std::string()
              : "\nWritten by an earlier Vantage version, before these metrics existed (their cells read \"not "
                "recorded\"):\n" +
                    unrecorded_note)
      << "\nGroups (for the plots): ";
    int k = 0;
    for (const auto& [key, m] : groups) o << (k ? ", " : "") << "g" << k << " = " << key, ++k;
    o << "\n";
  });
  writeFileAtomically(out + "/summary.csv", [&](std::ostream& o) { o << csv.str(); });
  writeFileAtomically(out + "/curves.csv", [&](std::ostream& o) { o << curves.str(); });
  {
    nlohmann::json legend = nlohmann::json::object();
    int k = 0;
    for (const auto& [key, m] : groups) legend["g" + std::to_string(k++)] = nlohmann::json::parse(key);
    writeFileAtomically(out + "/groups.json", [&](std::ostream& o) { o << legend.dump(2) << "\n"; });
  }
  if (options.html) writeHtml(dir, axes, metrics, page_groups, runs.size(), options.registry);
  if (options.plots) {
    // Debian's matplotlib, through /usr/bin/python3 (the python3 first on PATH may not see it).
    const fs::path script = sharedFile("plot_report.py");
    const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    if (script.empty()) {
      spdlog::warn("report: plot_report.py not found next to vantage; no plots");
    } else {
      const std::string cmd = python + " \"" + script.string() + "\" \"" + out + "\"";
      if (std::system(cmd.c_str()) != 0) spdlog::warn("report: plotting failed (is python3-matplotlib installed?)");
    }
  }
  return table;
}

}  // namespace vantage::experiments
