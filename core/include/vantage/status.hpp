#pragma once
// Every outcome Vantage reports, one pattern: an enum class, toString() giving its snake_case
// word (as written in summary.json, iterations.csv and the sweep database) and parse() back.
// Algorithm outcomes are statuses, never exceptions.
#include <string>

namespace vantage {

enum class OptimizerStatus { Success, NoValidView };
enum class PlanStatus { Success, Blocked, Timeout, InvalidGoal };
enum class ExecutionStatus { Success, Aborted, Interrupted };
enum class ModelStatus { Success, Failed };
/// How a mission ended: success (it ran its loop to a termination), failed (an error stopped
/// it; the reason says which), interrupted (SIGINT/SIGTERM; what was collected is written).
enum class MissionStatus { Success, Failed, Interrupted };
/// Why the mission's loop stopped.
enum class Termination {
  None,
  MaxViews,
  MinGain,
  MinUnknownChange,
  NoValidView,
  PlanFailed,
  ExecutionAborted,
  Interrupted
};

const char* toString(OptimizerStatus s);
const char* toString(PlanStatus s);
const char* toString(ExecutionStatus s);
const char* toString(ModelStatus s);
const char* toString(MissionStatus s);
const char* toString(Termination t);

/// The enum value whose toString() is `word`; false when there is none.
bool parse(const std::string& word, OptimizerStatus& out);
bool parse(const std::string& word, PlanStatus& out);
bool parse(const std::string& word, ExecutionStatus& out);
bool parse(const std::string& word, ModelStatus& out);
bool parse(const std::string& word, MissionStatus& out);
bool parse(const std::string& word, Termination& out);

}  // namespace vantage
