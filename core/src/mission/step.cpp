// Stage 3: one next-best-view step.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#include "stages.hpp"
#include "vantage/errors.hpp"

namespace vantage::mission {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }
bool isFree(const Roles& roles, const Eigen::Vector3d& p) {
  return callPlugin(*roles.collision, Role::CollisionChecker, "checking a position",
                    [&] { return roles.collision->isFree(p); });
}
}  // namespace

PlanResult planWithFallback(Roles& roles, const PlanningContext& ctx, const OptimizerResult& res,
                            const std::vector<double>& scores, int attempts, IterationRecord& row) {
  const View here = roles.executor->currentView();
  const auto planTo = [&](const View& goal, int seed_index) {
    return callPlugin(*roles.planner, Role::PathPlanner, "planning a path", [&] {
      return roles.planner->plan({here, goal, seed_index});
    });
  };
  PlanResult plan = planTo(res.best, res.seed_index);
  if (plan.status == PlanStatus::Success) return plan;
  const auto& initial = ctx.initialViews();
  std::vector<EvaluatedView> candidates;
  for (std::size_t k = 0; k < initial.size(); ++k)
    if (scores[k] > 0 && isFree(roles, initial[k].position_m))
      candidates.push_back({initial[k], scores[k], ViewKind::Initial, int(k)});
  for (const auto& ev : res.evaluated)
    if (ev.kind != ViewKind::Rejected && ev.score > 0) candidates.push_back(ev);
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const EvaluatedView& a, const EvaluatedView& b) { return a.score > b.score; });
  for (std::size_t c = 0; c < candidates.size() && int(c) + 1 < attempts; ++c) {
    if ((candidates[c].view.position_m - res.best.position_m).norm() < 1e-9) continue;
    spdlog::info("view {}: no path to the best view ({}); trying the candidate scoring {:.1f}", row.iteration,
                 plan.message, candidates[c].score);
    PlanResult alt = planTo(candidates[c].view, candidates[c].seed_index);
    if (alt.status == PlanStatus::Success) {
      row.chosen = candidates[c].view;
      row.chosen_score = candidates[c].score;
      row.seed_index = candidates[c].seed_index;
      return alt;
    }
  }
  return plan;
}

StepResult runStep(int i, Roles& roles, PlanningContext& ctx, WorldModel& map, const TerminationConfig& term,
                   std::vector<ViewRow>& views, bool help_clouds) {
  StepResult out;
  IterationRecord& row = out.record;
  row.iteration = i;
  const Box3d& target = ctx.target().box();
  row.unknown_before = row.unknown_after = map.countUnknown(target);

  // Score the initial views; those the UAV cannot occupy are rejected.
  auto t = Clock::now();
  const auto& initial = ctx.initialViews();
  std::vector<double> scores(initial.size(), 0.0);
  callPlugin(*roles.scorer, Role::Scorer, "scoring the initial views",
             [&] { roles.scorer->scoreBatch(initial, scores); });
  std::vector<double> step_scores;
  for (std::size_t k = 0; k < initial.size(); ++k) {
    const bool ok = isFree(roles, initial[k].position_m);
    if (!ok)
      scores[k] = 0.0;
    else
      step_scores.push_back(scores[k]);
    views.push_back({i, {initial[k], scores[k], ok ? ViewKind::Initial : ViewKind::Rejected, int(k)}});
  }
  row.t_score_s = seconds(t);

  t = Clock::now();
  // A scorer that throws only here, inside the optimizer's search, is reported as the optimizer.
  const OptimizerResult res = callPlugin(*roles.optimizer, Role::Optimizer, "optimizing the view",
                                         [&] { return roles.optimizer->optimize(initial, scores); });
  row.t_optimize_s = seconds(t);
  for (const auto& ev : res.evaluated) {
    views.push_back({i, ev});
    if (ev.kind != ViewKind::Rejected) step_scores.push_back(ev.score);
  }
  row.views_evaluated = step_scores.size();
  row.cache_hits = res.cache_hits;
  row.buckets = scoreBuckets(step_scores);
  for (double s : step_scores) row.max_score = std::max(row.max_score, s);
  row.chosen = res.best;
  row.chosen_score = res.best_score;
  row.optimizer_message = res.message;
  row.seed_index = res.seed_index;
  spdlog::info(
      "view {}: {} unknown cells, {} views evaluated ({} cache hits), best score {:.1f} at ({:.2f}, {:.2f}, "
      "{:.2f}) yaw {:.0f} deg",
      i, row.unknown_before, row.views_evaluated, row.cache_hits, res.best_score, res.best.position_m.x(),
      res.best.position_m.y(), res.best.position_m.z(), rad2deg(res.best.yaw_rad));
  if (res.status != OptimizerStatus::Success) {
    row.step_outcome = "no_valid_view";
    out.stop = Termination::NoValidView;
    out.reason = res.message;
    return out;
  }
  // The first view is always flown: on an empty map gains built on observed surfaces (rear
  // side, proximity, area factor) are zero everywhere, and a first look is what they need.
  if (i > 0 && res.best_score <= term.min_gain) {
    row.step_outcome = "not_flown";
    out.stop = Termination::MinGain;
    out.reason = "best score " + std::to_string(res.best_score) + " <= termination.min_gain";
    return out;
  }

  t = Clock::now();
  const PlanResult plan = planWithFallback(roles, ctx, res, scores, term.plan_attempts, row);
  row.t_plan_s = seconds(t);
  row.plan_status = plan.status;
  if (plan.status != PlanStatus::Success) {
    row.step_outcome = "plan_failed";
    out.stop = Termination::PlanFailed;
    out.reason = "path planner: " + plan.message;
    spdlog::warn("view {}: no path ({}): {}", i, toString(plan.status), plan.message);
    return out;
  }

  t = Clock::now();
  out.execution = callPlugin(*roles.executor, Role::Executor, "flying the path",
                             [&] { return roles.executor->execute(plan.waypoints, i); });
  row.t_execute_s = seconds(t);
  const ExecutionResult& ex = out.execution;
  if (!ex.true_poses.empty() && ex.true_poses.size() != ex.captures.size())
    throw PluginError("executor '" + roles.executor->type() + "' returned " + std::to_string(ex.true_poses.size()) +
                      " true poses for " + std::to_string(ex.captures.size()) + " captures");
  ctx.setUavView(roles.executor->currentView());
  row.step_outcome = ex.status == ExecutionStatus::Success ? "flown" : toString(ex.status);
  row.path_length_m = ex.path_length_m;
  row.flight_time_s = ex.flight_time_s;

  t = Clock::now();
  for (const auto& c : ex.captures) {
    if (c.kind == CaptureKind::Help) {
      ++row.help_clouds;
      if (!help_clouds) continue;
    }
    // The map is updated at the pose the UAV believes, as a real UAV would.
    map.insertCloud(toWorld(c.points_camera, c.T_world_camera_estimated), c.T_world_camera_estimated.translation(),
                    ctx.threads());
  }
  row.t_map_s = seconds(t);
  row.unknown_after = map.countUnknown(target);

  if (ex.status == ExecutionStatus::Interrupted) {
    out.stop = Termination::Interrupted;
    out.reason = ex.message;
  } else if (ex.status != ExecutionStatus::Success) {
    out.stop = Termination::ExecutionAborted;
    out.reason = ex.message;
  } else {
    const long change = long(row.unknown_before) - long(row.unknown_after);
    if (change < term.min_unknown_change) {
      out.stop = Termination::MinUnknownChange;
      out.reason = "unknown cells changed by " + std::to_string(change);
    }
  }
  return out;
}

}  // namespace vantage::mission
