#include "vantage/experiments/sweep_database.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "vantage/errors.hpp"
#include "vantage/outputs.hpp"

namespace vantage::experiments {

namespace {

// The sweep's own columns of `runs`; every other column is a summary field or an axis.
const char* kRunColumns =
    "run_id TEXT PRIMARY KEY, sweep TEXT, variant TEXT, params TEXT, config_hash TEXT, error TEXT, wall_s REAL, "
    "finished_at TEXT";
// Columns a database made by an earlier version may lack, added on open.
const std::vector<std::pair<std::string, std::string>> kLaterRunColumns = {{"config_hash", "TEXT"}};

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st_, nullptr) != SQLITE_OK)
      throw IoError("database '" + path + "': " + sqlite3_errmsg(db) + " (in: " + sql.substr(0, 80) + ")");
  }
  ~Statement() { sqlite3_finalize(st_); }
  void text(int i, const std::string& v) { sqlite3_bind_text(st_, i, v.c_str(), -1, SQLITE_TRANSIENT); }
  void value(int i, const nlohmann::json* v, FieldType type) {
    if (!v || v->is_null())
      sqlite3_bind_null(st_, i);
    else if (type == FieldType::Text)
      text(i, v->is_string() ? v->get<std::string>() : v->dump());
    else if (type == FieldType::Int && v->is_number_integer())
      sqlite3_bind_int64(st_, i, v->get<sqlite3_int64>());
    else if (v->is_number())
      sqlite3_bind_double(st_, i, v->get<double>());
    else
      text(i, v->dump());
  }
  bool step() { return sqlite3_step(st_) == SQLITE_ROW; }
  int done() { return sqlite3_step(st_); }
  void reset() { sqlite3_reset(st_); }
  sqlite3_stmt* raw() { return st_; }

 private:
  sqlite3_stmt* st_ = nullptr;
};

// The value at a dotted path ("model.chamfer_m"), or nullptr when a part is missing.
const nlohmann::json* at(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* cur = &j;
  std::size_t from = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', from);
    const std::string part = dotted.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    if (!cur->is_object() || !cur->contains(part)) return nullptr;
    cur = &(*cur)[part];
    if (dot == std::string::npos) return cur;
    from = dot + 1;
  }
}

}  // namespace

std::string axisColumn(const std::string& axis) {
  std::string c = "ax_" + fileSafe(axis);
  std::replace(c.begin(), c.end(), '.', '_');
  std::replace(c.begin(), c.end(), '-', '_');
  return c;
}

SweepDatabase::SweepDatabase(const std::string& path, const SweepPlan& plan) : path_(path) {
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw IoError("cannot open database '" + path + "': " + why);
  }
  sqlite3_busy_timeout(db_, 10000);
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=NORMAL");
  std::string runs = std::string("CREATE TABLE IF NOT EXISTS runs (") + kRunColumns;
  for (const auto& f : summaryFields()) runs += ", \"" + columnName(f.name) + "\" " + sqlType(f.type);
  exec(runs + ")");
  std::string its = "CREATE TABLE IF NOT EXISTS iterations (run_id TEXT";
  for (const auto& f : iterationFields()) its += ", \"" + columnName(f.name) + "\" " + sqlType(f.type);
  exec(its + ", PRIMARY KEY (run_id, iteration))");
  exec("CREATE TABLE IF NOT EXISTS sweep (key TEXT PRIMARY KEY, value TEXT)");
  // One column per swept key, added when a sweep brings a new one.
  std::set<std::string> have;
  {
    Statement st(db_, "PRAGMA table_info(runs)", path_);
    while (st.step()) have.insert(reinterpret_cast<const char*>(sqlite3_column_text(st.raw(), 1)));
  }
  for (const auto& a : plan.axes)
    if (!have.count(axisColumn(a))) exec("ALTER TABLE runs ADD COLUMN \"" + axisColumn(a) + "\" TEXT");
  for (const auto& [c, type] : kLaterRunColumns)
    if (!have.count(c)) exec("ALTER TABLE runs ADD COLUMN \"" + c + "\" " + type);
  for (const auto& f : summaryFields())
    if (!have.count(columnName(f.name)))
      exec("ALTER TABLE runs ADD COLUMN \"" + columnName(f.name) + "\" " + sqlType(f.type));
  Statement ins(db_, "INSERT OR REPLACE INTO sweep (key, value) VALUES (?, ?)", path_);
  const nlohmann::json axes = plan.axes;
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
           {"name", plan.name}, {"file", plan.file}, {"base", plan.base}, {"axes", axes.dump()}}) {
    ins.text(1, k);
    ins.text(2, v);
    ins.done();
    ins.reset();
  }
}

SweepDatabase::~SweepDatabase() { sqlite3_close(db_); }

void SweepDatabase::exec(const std::string& sql) {
  char* msg = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &msg) != SQLITE_OK) {
    const std::string m = msg ? msg : "?";
    sqlite3_free(msg);
    throw IoError("database '" + path_ + "': " + m + " (in: " + sql.substr(0, 80) + ")");
  }
}

std::map<std::string, std::string> SweepDatabase::finishedRuns(bool retry_failed) {
  std::map<std::string, std::string> out;
  Statement st(db_,
               retry_failed ? "SELECT run_id, config_hash FROM runs WHERE status = 'success'"
                            : "SELECT run_id, config_hash FROM runs WHERE status IN ('success', 'failed')",
               path_);
  while (st.step()) {
    const auto* hash = sqlite3_column_text(st.raw(), 1);
    out[reinterpret_cast<const char*>(sqlite3_column_text(st.raw(), 0))] =
        hash ? reinterpret_cast<const char*>(hash) : "";
  }
  return out;
}

std::string SweepDatabase::record(const SweepPlan& plan, const SweepRun& run, const std::string& summary_text,
                                  bool process_ok, std::string error, double wall_s, std::string* recorded_error) {
  nlohmann::json s = nlohmann::json::object();
  if (!summary_text.empty()) {
    try {
      s = nlohmann::json::parse(summary_text);
    } catch (const std::exception& e) {
      process_ok = false;
      if (error.empty()) error = std::string("unreadable summary.json: ") + e.what();
    }
  }
  bool ok = process_ok && s.value("status", "") == "success";
  if (!ok && error.empty()) error = s.value("reason", std::string("no summary.json"));
  // A successful run must carry every field; ground-truth fields only where it had a truth.
  const bool truth = at(s, "ground_truth.available") && at(s, "ground_truth.available")->is_boolean() &&
                     at(s, "ground_truth.available")->get<bool>();
  if (ok)
    for (const auto& f : summaryFields())
      if (!at(s, f.name) && (truth || !f.ground_truth)) {
        ok = false;
        error = "summary.json has no field '" + f.name + "' (written by another Vantage version?)";
        break;
      }
  std::string status = ok ? "success" : "failed";
  if (recorded_error) *recorded_error = ok ? "" : error;

  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : run.values) params[k] = v;
  std::string cols = "run_id, sweep, variant, params, config_hash, error, wall_s, finished_at";
  std::string marks = "?, ?, ?, ?, ?, ?, ?, datetime('now')";
  for (const auto& f : summaryFields()) cols += ", \"" + columnName(f.name) + "\"", marks += ", ?";
  for (const auto& [k, v] : run.values) cols += ", \"" + axisColumn(k) + "\"", marks += ", ?";
  exec("BEGIN IMMEDIATE");
  try {
    Statement st(db_, "INSERT OR REPLACE INTO runs (" + cols + ") VALUES (" + marks + ")", path_);
    int i = 1;
    st.text(i++, run.id);
    st.text(i++, plan.name);
    st.text(i++, run.variant);
    st.text(i++, params.dump());
    st.text(i++, run.config_hash);
    st.text(i++, ok ? "" : error);
    sqlite3_bind_double(st.raw(), i++, wall_s);
    for (const auto& f : summaryFields()) {
      // The sweep knows a run's status and seed even when the run wrote no summary.
      if (f.name == "status")
        st.text(i++, status);
      else if (f.name == "seed")
        sqlite3_bind_int64(st.raw(), i++, static_cast<sqlite3_int64>(run.seed));
      else
        st.value(i++, at(s, f.name), f.type);
    }
    for (const auto& kv : run.values) st.text(i++, kv.second);
    if (st.done() != SQLITE_DONE) throw IoError("cannot record run " + run.id + ": " + sqlite3_errmsg(db_));
    Statement del(db_, "DELETE FROM iterations WHERE run_id = ?", path_);
    del.text(1, run.id);
    del.done();
    std::string icols = "run_id", imarks = "?";
    for (const auto& f : iterationFields()) icols += ", \"" + columnName(f.name) + "\"", imarks += ", ?";
    Statement it(db_, "INSERT INTO iterations (" + icols + ") VALUES (" + imarks + ")", path_);
    if (ok)
      for (const auto& row : s.value("iterations", nlohmann::json::array())) {
        it.text(1, run.id);
        int c = 2;
        for (const auto& f : iterationFields()) it.value(c++, at(row, f.name), f.type);
        if (it.done() != SQLITE_DONE)
          throw IoError("cannot record the steps of run " + run.id + ": " + sqlite3_errmsg(db_));
        it.reset();
      }
    exec("COMMIT");
  } catch (...) {
    exec("ROLLBACK");
    throw;
  }
  return status;
}

}  // namespace vantage::experiments
