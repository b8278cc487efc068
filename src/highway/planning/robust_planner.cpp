#include <lpvbox/errors.hpp>
#include <lpvbox/highway/prediction/scenario_prediction_options.hpp>
#include <lpvbox/highway/planning/robust_planner.hpp>
#include <lpvbox/highway/prediction/traffic_predictor.hpp>
#include <lpvbox/highway/traffic/vehicle_model.hpp>
#include <lpvbox/prediction.hpp>

#include "../prediction/bicycle_period.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <iterator>
#include <mutex>
#include <numbers>
#include <numeric>
#include <optional>
#include <span>
#include <string>
#include <system_error>
#include <thread>
#include <utility>

namespace lpvbox::highway {

namespace {

/// Ties go to the earliest action of this order (along the sequence, lexicographically).
constexpr std::array<MetaAction, 5> kPreference{MetaAction::idle, MetaAction::lane_left,
                                                MetaAction::lane_right, MetaAction::faster,
                                                MetaAction::slower};

/// Outward slack of the footprint extents: covers the rounding of cos, sin and the sums.
constexpr double kExtentSlack = 1e-9;

std::size_t index_of(MetaAction action) { return static_cast<std::size_t>(action); }

/// max over psi in [lo, hi] of c |cos psi| + s |sin psi| (c, s >= 0). The function has period
/// pi, is even, and on [0, pi/2] equals hypot(c, s) cos(psi - atan2(s, c)): its maxima are at
/// +-atan2(s, c) + m pi, its other extrema (minima, kinks) at multiples of pi/2.
double max_extent(double c, double s, double lo, double hi) {
  const double peak = std::hypot(c, s);
  if (!(hi - lo < std::numbers::pi)) return peak;  // a whole period, or not a number
  const auto at = [c, s](double psi) {
    return c * std::abs(std::cos(psi)) + s * std::abs(std::sin(psi));
  };
  double best = std::max(at(lo), at(hi));
  const double phi = std::atan2(s, c);
  for (const double base : {phi, -phi}) {
    const double m = std::ceil((lo - base) / std::numbers::pi);
    if (base + m * std::numbers::pi <= hi) best = peak;
  }
  return best;
}

void validate(const PlannerOptions& o) {
  const auto fail = [](const std::string& field, const std::string& expected, double got) {
    throw InputError("planner." + field + ": expected " + expected + ", got " +
                     std::to_string(got));
  };
  if (o.depth < 1 || o.depth > 6) fail("depth", "an integer in [1, 6]", o.depth);
  if (!(o.discount >= 0.0 && o.discount <= 1.0)) fail("discount", "a number in [0, 1]", o.discount);
  if (o.substeps < 1) fail("substeps", "an integer >= 1", o.substeps);
  if (o.threads < 1 || o.threads > 64) fail("threads", "an integer in [1, 64]", o.threads);
  if (!(o.margin >= 0.0) || !std::isfinite(o.margin)) fail("margin", "a number >= 0", o.margin);
  if (!(o.high_speed_reward >= 0.0 && o.right_lane_reward >= 0.0 &&
        o.high_speed_reward + o.right_lane_reward > 0.0))
    fail("high_speed_reward", "rewards >= 0 with a positive sum", o.high_speed_reward);
  if (!(o.reward_speed_range[1] > o.reward_speed_range[0]))
    fail("reward_speed_range[1]", "a speed above reward_speed_range[0]", o.reward_speed_range[1]);
  if (!std::isfinite(o.collision_reward)) fail("collision_reward", "a number", o.collision_reward);
  if (!whole_steps(o.prediction.decision_period, o.prediction.dt))
    fail("prediction.decision_period", "a whole number of steps of dt",
         o.prediction.decision_period);
  // The plans of one first action share their states over one decision period only.
  if (!(o.prediction.bicycle_period >= 0.0 &&
        o.prediction.bicycle_period <= o.prediction.decision_period))
    fail("prediction.bicycle_period", "a number in [0, prediction.decision_period]",
         o.prediction.bicycle_period);
}

/// One distinct ego plan (a leaf of the search tree) and, once predicted, its worst case.
struct Candidate {
  std::vector<MetaAction> sequence;  ///< the first sequence (preference order) giving it
  EgoPlan plan;
  std::vector<double> rewards;  ///< r_j, j = 1..depth, on the plan's own states
  double safe_value = 0.0;      ///< V when no step is unsafe
  bool evaluated = false;
  int crash_level = 0;  ///< j_c in 1..depth, depth + 1 when safe
  long long crash_step = 0;  ///< k_c in 1..K, the first step that may overlap; K + 1 when safe
  long long contact = 0;     ///< the steps of [k_c, k_c + D) that may overlap (0 when safe)
  /// The steps k >= k_c at which a vehicle's box starts to overlap the plan (overlap at k, not
  /// at k - 1), over every vehicle, ascending; made only for plans that tie on (k_c, contact).
  std::vector<long long> onsets;
  bool onsets_made = false;
  std::size_t first = 0;     ///< its first action's index among the distinct ones
  double value = 0.0;
  std::optional<ConstrainingBox> constraint;
  /// Completed laterally where it decided the crash step; fully for the chosen plan.
  std::optional<DeferredPrediction> prediction;
};

/// What an overlap test does with a vehicle whose lateral rows are deferred (its box has any y).
enum class Pending {
  complete,  ///< make its rows, then test
  skip,      ///< no overlap
  any_lane,  ///< test its box as it is, any y
};

/// +1 when onsets `a` rank above `b` (at the first difference the later step, or no more
/// onsets where b has one), -1 below, 0 when equal.
int compare_onsets(const std::vector<long long>& a, const std::vector<long long>& b) {
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    if (a[i] != b[i]) return a[i] > b[i] ? 1 : -1;
  return a.size() == b.size() ? 0 : (a.size() < b.size() ? 1 : -1);
}

/// (k_c, contact steps, onsets, V) lexicographically (a later first contact, then fewer steps
/// of contact, then later or fewer onsets, then a higher value); a tie is no improvement (the
/// earlier candidate stays). The onsets must be made when the first two tie (rank()).
bool better(const Candidate& a, const Candidate& b) {
  if (a.crash_step != b.crash_step) return a.crash_step > b.crash_step;
  if (a.contact != b.contact) return a.contact < b.contact;
  LPVBOX_DEMAND(a.onsets_made && b.onsets_made);
  if (const int c = compare_onsets(a.onsets, b.onsets); c != 0) return c > 0;
  return a.value > b.value;
}

/// The distinct plans, depth first in preference order, sharing the prefixes' integration.
class TreeBuilder {
 public:
  TreeBuilder(const PlannerOptions& options, const Road& road, int ego_id, long long per_decision)
      : options_(options), road_(road), ego_id_(ego_id), per_decision_(per_decision) {}

  /// The leaves below the first action `first` from the ego at `state` with targets `ego`.
  void expand_first(MetaAction first, const EgoController& ego, const VehicleState& state,
                    std::vector<Candidate>& out) {
    states_ = {state};
    lanes_ = {ego.target_lane()};
    const std::array<MetaAction, 1> only{first};
    expand(0, only, ego, state, out);
  }

 private:
  /// Expands the decision number `level` (at plan step level * D) over `actions`, from the ego at
  /// `state` with targets `ego` (before the action); appends the leaves to `out`.
  void expand(int level, std::span<const MetaAction> actions, const EgoController& ego,
              const VehicleState& state, std::vector<Candidate>& out) {
    std::vector<EgoController> seen;
    for (const MetaAction action : actions) {
      EgoController next = ego;
      next.apply(action, road_);
      if (std::find(seen.begin(), seen.end(), next) != seen.end()) continue;  // same plans
      seen.push_back(next);
      const std::size_t mark = states_.size();
      sequence_.push_back(action);
      lanes_.back() = next.target_lane();  // in force from this decision's step
      VehicleState z = state;
      for (long long k = 0; k < per_decision_; ++k) {
        step_ego(next, z, options_.prediction.dt, options_.substeps);
        states_.push_back(z);
        lanes_.push_back(next.target_lane());
      }
      rewards_.push_back(step_reward(z, road_.lanes, options_));
      if (level + 1 < options_.depth) {
        expand(level + 1, kPreference, next, z, out);
      } else {
        Candidate leaf;
        leaf.sequence = sequence_;
        leaf.plan.id = ego_id_;
        leaf.plan.states = states_;
        leaf.plan.target_lanes = lanes_;
        leaf.rewards = rewards_;
        double weight = 1.0;
        for (const double r : rewards_) {
          leaf.safe_value += weight * r;
          weight *= options_.discount;
        }
        out.push_back(std::move(leaf));
      }
      rewards_.pop_back();
      sequence_.pop_back();
      states_.resize(mark);
      lanes_.resize(mark);
    }
  }

  const PlannerOptions& options_;
  const Road& road_;
  int ego_id_;
  long long per_decision_;
  std::vector<MetaAction> sequence_;
  std::vector<VehicleState> states_;
  std::vector<int> lanes_;
  std::vector<double> rewards_;
};

}  // namespace

HalfExtents footprint_half_extents(const Bounds& heading) {
  const double half_length = kVehicleLength / 2.0;
  const double half_width = kVehicleWidth / 2.0;
  return HalfExtents{max_extent(half_length, half_width, heading[0], heading[1]) + kExtentSlack,
                     max_extent(half_width, half_length, heading[0], heading[1]) + kExtentSlack};
}

namespace {

/// The distance between the centres of two footprints, along x or y, beyond which they cannot
/// overlap (with `margin`) whatever their headings: twice a footprint's half diagonal.
double overlap_reach(double margin) {
  static const double peak = std::hypot(kVehicleLength / 2.0, kVehicleWidth / 2.0) + kExtentSlack;
  return 2.0 * peak + margin;
}

}  // namespace

bool may_overlap(const VehicleState& ego, const StateBox& other, double margin) {
  // First with the largest extent of a footprint over every heading: apart then is apart for
  // the exact extents too, and most pairs are far apart (no sin or cos).
  const double reach = overlap_reach(margin);
  if (ego.x + reach < other.x[0] || other.x[1] + reach < ego.x || ego.y + reach < other.y[0] ||
      other.y[1] + reach < ego.y)
    return false;
  const HalfExtents e = footprint_half_extents({ego.heading, ego.heading});
  const HalfExtents o = footprint_half_extents(other.heading);
  const double ex = e.x + margin;
  const double ey = e.y + margin;
  // Separated when one interval lies strictly beyond the other; NaN compares false: overlap.
  const bool apart_x = ego.x + ex < other.x[0] - o.x || other.x[1] + o.x < ego.x - ex;
  const bool apart_y = ego.y + ey < other.y[0] - o.y || other.y[1] + o.y < ego.y - ey;
  return !(apart_x || apart_y);
}

double step_reward(const VehicleState& state, int lanes, const PlannerOptions& options) {
  const auto& [low, high] = options.reward_speed_range;
  const double speed = std::clamp((state.v - low) / (high - low), 0.0, 1.0);
  const Road road{lanes};
  const double lane =
      static_cast<double>(road.lane_of(state.y)) / static_cast<double>(std::max(lanes - 1, 1));
  return (options.high_speed_reward * speed + options.right_lane_reward * lane) /
         (options.high_speed_reward + options.right_lane_reward);
}

namespace {

/// Runs work(worker, item) for every item in [0, items) on `workers` threads (this one and
/// workers - 1 helpers; a helper that cannot start: its share runs here), each worker taking
/// the next item, then idle() once none is left. The first exception of an item, in item
/// order, is rethrown after all ended.
void on_threads(std::size_t workers, std::size_t items,
                const std::function<void(std::size_t, std::size_t)>& work,
                const std::function<void()>& idle = {}) {
  std::vector<std::exception_ptr> errors(items);
  std::atomic<std::size_t> next{0};
  const auto run = [&](std::size_t worker) {
    for (std::size_t item; (item = next.fetch_add(1)) < items;) {
      try {
        work(worker, item);
      } catch (...) {
        errors[item] = std::current_exception();
      }
    }
    if (idle) idle();  // (must not throw)
  };
  std::vector<std::thread> helpers;
  for (std::size_t w = 1; w < workers; ++w) {
    try {
      helpers.emplace_back(run, w);
    } catch (const std::system_error&) {
      break;  // the items left run here
    }
  }
  run(0);  // run() catches everything: the joins are always reached
  for (std::thread& helper : helpers) helper.join();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

/// The plans' evaluations of one decision, shared between its workers. A worker whose
/// searches are done helps (help()): it evaluates, ahead of their owners, plans of the searches
/// marked hot (so far only unsafe plans: all of them are then likely to be predicted), from the
/// back of their order, while the owner goes on from the front. An evaluation is the same
/// whoever makes it, and each search consumes them in its own order (obtain()), so the
/// decision and its counts are those of one thread; a helper's evaluation that the search
/// never consumes (it found a safe plan) is wasted, at most one per helper in progress.
class SharedEvaluations {
 public:
  using Compute = std::function<void(std::size_t)>;
  SharedEvaluations(std::size_t plans, const std::vector<std::vector<std::size_t>>& orders,
                    Compute compute)
      : progress_(plans),
        orders_(orders),
        hot_(orders.size(), 0),
        done_(orders.size(), 0),
        compute_(std::move(compute)) {}

  /// Plan `c`'s evaluation for its search: made here, or waited for when a helper is on it.
  void obtain(std::size_t c) {
    for (;;) {
      int expected = free;
      if (progress_[c].compare_exchange_strong(expected, running)) {
        try {
          compute_(c);
        } catch (...) {
          release(c, free);
          throw;
        }
        release(c, made);
        return;
      }
      if (expected == made) return;
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return progress_[c].load() != running; });
      if (progress_[c].load() == made) return;  // (free: the helper failed; make it here)
    }
  }
  /// Search `r`'s plans so far were all unsafe: helpers may take its later ones.
  void mark_hot(std::size_t r) { set(hot_, r); }
  /// Search `r` ended.
  void mark_done(std::size_t r) { set(done_, r); }
  /// A worker without a search of its own: helps until every search has ended.
  void help() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (std::find(done_.begin(), done_.end(), 0) != done_.end()) {  // a search still runs
      const std::optional<std::size_t> c = pick();
      if (!c) {
        changed_.wait(lock);
        continue;
      }
      lock.unlock();
      int result = made;
      try {
        compute_(*c);
      } catch (...) {
        result = free;  // its search makes it again, and gets the error itself
      }
      lock.lock();
      progress_[*c].store(result);
      changed_.notify_all();
    }
  }

 private:
  static constexpr int free = 0, running = 1, made = 2;
  void release(std::size_t c, int state) {
    const std::lock_guard<std::mutex> lock(mutex_);
    progress_[c].store(state);
    changed_.notify_all();
  }
  void set(std::vector<char>& flags, std::size_t r) {
    const std::lock_guard<std::mutex> lock(mutex_);
    flags[r] = 1;
    changed_.notify_all();
  }
  /// (mutex_ held) The last free plan of the hot search with the most free plans, taken.
  std::optional<std::size_t> pick() {
    std::optional<std::size_t> search;
    std::size_t most = 0;
    for (std::size_t r = 0; r < orders_.size(); ++r) {
      if (hot_[r] == 0 || done_[r] != 0) continue;
      const auto count = static_cast<std::size_t>(
          std::count_if(orders_[r].begin(), orders_[r].end(),
                        [&](std::size_t c) { return progress_[c].load() == free; }));
      if (count > most) {
        most = count;
        search = r;
      }
    }
    if (!search) return std::nullopt;
    for (auto it = orders_[*search].rbegin(); it != orders_[*search].rend(); ++it) {
      int expected = free;
      if (progress_[*it].compare_exchange_strong(expected, running)) return *it;
    }
    return std::nullopt;
  }

  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::atomic<int>> progress_;  // free, running (by one worker) or made, per plan
  const std::vector<std::vector<std::size_t>>& orders_;
  std::vector<char> hot_, done_;  // per search (mutex_ held)
  Compute compute_;
};

}  // namespace

RobustPlanner::RobustPlanner(PlannerOptions options) : options_(std::move(options)) {
  validate(options_);
}

PlanDecision RobustPlanner::decide(const TrafficSnapshot& snapshot, const EgoController& ego,
                                   const VehicleState& ego_state) const {
  const auto started = std::chrono::steady_clock::now();
  const PlannerOptions& o = options_;
  validate(o);
  const long long per_decision = *whole_steps(o.prediction.decision_period, o.prediction.dt);
  const long long steps = per_decision * o.depth;
  HighwayPredictionOptions prediction_options = o.prediction;
  prediction_options.horizon = static_cast<double>(steps) * o.prediction.dt;
  LPVBOX_DEMAND(step_count(prediction_options.horizon, prediction_options.dt) == steps);
  const Road road{snapshot.lanes};

  TrafficSnapshot known = snapshot;
  known.ego = EgoPlan{snapshot.ego.id, {ego_state}, {ego.target_lane()}};
  // With a bicycle period, the steps up to it (within the first decision, which the ego
  // executes before it decides again) are checked against a prediction with the bicycle's
  // remainders, made once per first action (its plans share those steps); the later ones
  // against the LPV form's, per plan.
  std::optional<TrafficPredictor> period_predictor;
  long long period_steps = 0;
  if (prediction_options.bicycle_period > 0.0 && !prediction_options.bicycle_remainders) {
    auto [lpv, period] = detail::split_bicycle_period(prediction_options);
    prediction_options = lpv;
    period_steps = step_count(period.horizon, period.dt);
    LPVBOX_DEMAND(period_steps >= 1 && period_steps <= per_decision);
    period_predictor.emplace(known, period);
  }
  const TrafficPredictor predictor(std::move(known), prediction_options);

  // The distinct plans, and for each first action the range of its plans (depth first, so
  // contiguous); an action that leaves the targets as an earlier one shares its range.
  std::vector<Candidate> candidates;
  std::array<std::pair<std::size_t, std::size_t>, 5> range{};
  std::vector<TrafficPrediction> period_predictions;  // per distinct first action
  {
    // The distinct first actions, then their subtrees, which are independent: integrated on up
    // to o.threads threads (each with its own builder), concatenated in preference order, so the
    // candidates are the same whatever the number of threads.
    std::vector<EgoController> firsts;
    std::vector<MetaAction> first_actions;
    std::array<std::size_t, 5> subtree_of{};
    for (const MetaAction action : kPreference) {
      EgoController first = ego;
      first.apply(action, road);
      const auto same = std::find(firsts.begin(), firsts.end(), first);
      subtree_of[index_of(action)] = static_cast<std::size_t>(same - firsts.begin());
      if (same != firsts.end()) continue;
      firsts.push_back(first);
      first_actions.push_back(action);
    }
    std::vector<std::vector<Candidate>> subtrees(first_actions.size());
    const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(o.threads), first_actions.size());
    on_threads(workers, first_actions.size(), [&](std::size_t, std::size_t f) {
      TreeBuilder tree(o, road, snapshot.ego.id, per_decision);
      tree.expand_first(first_actions[f], ego, ego_state, subtrees[f]);
    });
    std::vector<std::pair<std::size_t, std::size_t>> first_ranges;
    for (std::vector<Candidate>& subtree : subtrees) {
      const std::size_t begin = candidates.size();
      std::move(subtree.begin(), subtree.end(), std::back_inserter(candidates));
      first_ranges.emplace_back(begin, candidates.size());
    }
    for (const MetaAction action : kPreference) range[index_of(action)] = first_ranges[subtree_of[index_of(action)]];
    for (std::size_t f = 0; f < first_ranges.size(); ++f)
      for (std::size_t c = first_ranges[f].first; c < first_ranges[f].second; ++c)
        candidates[c].first = f;
    if (period_predictor) {
      period_predictions.resize(first_ranges.size());
      on_threads(workers, first_ranges.size(), [&](std::size_t, std::size_t f) {
        EgoPlan plan = candidates[first_ranges[f].first].plan;
        plan.states.resize(static_cast<std::size_t>(period_steps) + 1);
        plan.target_lanes.resize(plan.states.size());
        period_predictions[f] = period_predictor->predict(plan, overlap_reach(o.margin));
      });
    }
  }

  // Whether the plan may overlap a box of `p` at step k (a vehicle without rows is skipped),
  // with the box in `constraint` when given; on the steps of the bicycle period, a box of its
  // first action's period prediction instead. With `deferred` (whose prediction `p` is), a
  // pending vehicle is completed when its box, any y, may overlap: its completed boxes are
  // within, so the result is that of the complete prediction.
  const double reach = overlap_reach(o.margin);
  // The rows of step k: those of `p`, or on the steps of the bicycle period those of c's first
  // action's period prediction (complete: nothing deferred).
  const auto rows_at = [&](const TrafficPrediction& p, const Candidate& c,
                           long long k) -> const TrafficPrediction& {
    return k <= period_steps ? period_predictions[c.first] : p;
  };
  // Vehicle i's box (its first mode) that the plan may overlap at step k, null when none.
  const auto vehicle_overlaps = [&](const TrafficPrediction& p, std::size_t i, const Candidate& c,
                                    long long k, DeferredPrediction* deferred,
                                    Pending pending) -> const StateBox* {
    const auto ku = static_cast<std::size_t>(k);
    const TrafficPrediction* q = &rows_at(p, c, k);
    if (q != &p) deferred = nullptr;
    if (q->boxes[i].empty()) return nullptr;
    if (!may_overlap(c.plan.states[ku], q->boxes[i][ku], o.margin)) return nullptr;
    if (deferred != nullptr && deferred->pending(i)) {
      if (pending == Pending::any_lane) return &q->boxes[i][ku];
      if (pending == Pending::skip) return nullptr;
      deferred->complete(i);
      if (!may_overlap(c.plan.states[ku], q->boxes[i][ku], o.margin)) return nullptr;
    }
    // The worst case is the union of the modes (spec/highway.md), not their hull: the first
    // mode that may overlap is the constraint; none: this vehicle is no constraint.
    if (const std::vector<PredictedMode>& modes = modes_of(*q, i); !modes.empty()) {
      for (const PredictedMode& mode : modes)
        if (may_overlap(c.plan.states[ku], mode.boxes[ku], o.margin)) return &mode.boxes[ku];
      return nullptr;
    }
    return &q->boxes[i][ku];
  };
  const auto overlaps_at = [&](const TrafficPrediction& p, const Candidate& c, long long k,
                               std::optional<ConstrainingBox>* constraint,
                               DeferredPrediction* deferred, Pending pending = Pending::complete) {
    const TrafficPrediction& q = rows_at(p, c, k);
    for (std::size_t i = 0; i < q.boxes.size(); ++i) {
      const StateBox* box = vehicle_overlaps(p, i, c, k, deferred, pending);
      if (box == nullptr) continue;
      if (constraint != nullptr) *constraint = ConstrainingBox{c.sequence, q.ids[i], k, *box};
      return true;
    }
    return false;
  };
  // The first step k at which the plan may overlap a box (overlaps_at); K + 1 when none.
  const auto crash_of = [&](const TrafficPrediction& p, const Candidate& c,
                            std::optional<ConstrainingBox>* constraint,
                            DeferredPrediction* deferred = nullptr) -> long long {
    for (long long k = 1; k <= steps; ++k)
      if (overlaps_at(p, c, k, constraint, deferred)) return k;
    return steps + 1;
  };
  // The steps of one decision period from the crash step on at which the plan may overlap a
  // box: of the plans that may first touch a box at the same step, the one that touches for
  // fewer steps (it brakes away, or passes) is preferred. With the level or the step alone
  // they tie at V = -1 and the tie goes to IDLE: behind a slower vehicle whose box the ego
  // may touch within a few steps whatever it does, it then holds its speed into it. Counted
  // over the vehicles with their rows (the ones completed to find the crash step included),
  // none completed for it: a ranking, which need not be the complete prediction's, as long as
  // it is a function of the plan (the same in every search) at least the count over the
  // vehicles independent of the plan (the exact pruning's bound below).
  const auto contact_of = [&](const TrafficPrediction& p, const Candidate& c, long long crash,
                              DeferredPrediction* deferred = nullptr) {
    long long count = 0;
    for (long long k = crash; k <= std::min(steps, crash + per_decision - 1); ++k)
      count += overlaps_at(p, c, k, nullptr, deferred, Pending::skip) ? 1 : 0;
    return count;
  };
  // The onsets of plan c from `crash` on (Candidate::onsets), over every vehicle. When every
  // plan may touch a box early (a wide box of the first period, a vehicle beside the ego), the
  // plans tie on (k_c, contact) and V = -1; the onsets then prefer the one that adds no later
  // contact (it brakes behind the slower vehicle ahead rather than holding its speed into it).
  // A vehicle whose lateral rows were not needed for the crash step counts at its x box in any
  // lane, without completing it: a ranking, a function of the plan (which rows are made is),
  // that includes the independent vehicles' onsets (surely_worse's bound); completing them
  // gave the same decisions in the four families at up to twice the latency.
  const auto onsets_of = [&](const TrafficPrediction& p, const Candidate& c, long long crash,
                             DeferredPrediction* deferred = nullptr) {
    std::vector<long long> out;
    for (std::size_t i = 0; i < p.boxes.size(); ++i) {
      bool before = false;
      for (long long k = crash; k <= steps; ++k) {
        const bool now = vehicle_overlaps(p, i, c, k, deferred, Pending::any_lane) != nullptr;
        if (now && !before) out.push_back(k);
        before = now;
      }
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  const auto make_onsets = [&](Candidate& c) {
    if (c.onsets_made) return;
    if (c.crash_step <= steps)
      c.onsets = onsets_of(c.prediction->prediction(), c, c.crash_step, &*c.prediction);
    c.onsets_made = true;
  };
  // better(a, b), with the onsets made where it needs them.
  const auto rank = [&](Candidate& a, Candidate& b) {
    if (a.crash_step == b.crash_step && a.contact == b.contact) {
      make_onsets(a);
      make_onsets(b);
    }
    return better(a, b);
  };
  // The crash level of a crash step, and the plan's value with it.
  const auto level_of_step = [&](long long k) {
    return k > steps ? o.depth + 1 : static_cast<int>((k + per_decision - 1) / per_decision);
  };
  const auto value_with = [&](const Candidate& c, int crash_level) {
    double value = 0.0, weight = 1.0;
    for (int j = 1; j < crash_level && j <= o.depth; ++j) {
      value += weight * c.rewards[static_cast<std::size_t>(j - 1)];
      weight *= o.discount;
    }
    if (crash_level <= o.depth) value += weight * o.collision_reward;
    return value;
  };

  // The worst case of one plan: its prediction, the first step at which it may overlap.
  std::atomic<long long> predicted{0};
  const auto compute = [&](std::size_t index) {
    Candidate& c = candidates[index];
    // The vehicles farther along x than may_overlap's first test at every step cannot
    // constrain the plan: they are not predicted laterally.
    c.prediction = predictor.predict_deferred(c.plan, reach);
    c.crash_step = crash_of(c.prediction->prediction(), c, &c.constraint, &*c.prediction);
    c.contact = c.crash_step <= steps
                    ? contact_of(c.prediction->prediction(), c, c.crash_step, &*c.prediction)
                    : 0;
    c.crash_level = level_of_step(c.crash_step);
    c.value = value_with(c, c.crash_level);
  };
  // Whether plan c is surely worse than `best` (exact pruning): the vehicles that do not depend
  // on c have the boxes of every plan's prediction (TrafficPredictor::predict_independent), so
  // c's crash step is at most their first overlap k_b, and at k_b it touches at least on their
  // contact steps; with k_b before best's crash step, or at it with more contact steps, or with
  // as many and a lower value there (c's value at k_b is the largest it can have then), c is
  // worse.
  // A tie goes to the earlier plan: one after the best that can at most tie cannot win either
  // (nor against a later best, which ties only from before the best).
  const auto surely_worse = [&](std::size_t c, std::size_t best) {
    const Candidate& plan = candidates[c];
    Candidate& incumbent = candidates[best];
    const TrafficPrediction independent = predictor.predict_independent(plan.plan, reach);
    const long long k = crash_of(independent, plan, nullptr);
    if (k > steps) return false;
    if (incumbent.crash_step != k) return incumbent.crash_step > k;
    // At k_b the plan touches at least on the steps the independent vehicles do.
    const long long contact = contact_of(independent, plan, k);
    if (contact != incumbent.contact) return contact > incumbent.contact;
    // The plan's onsets include the independent vehicles' (their boxes are its own), so they
    // rank at most as theirs.
    make_onsets(incumbent);
    if (const int d = compare_onsets(onsets_of(independent, plan, k), incumbent.onsets); d != 0)
      return d < 0;
    const double value = value_with(plan, level_of_step(k));
    return incumbent.value > value || (incumbent.value == value && c > best);
  };

  // The searches of distinct first actions are independent (disjoint plans; an action that is
  // another's twin shares its range, so its best): on up to o.threads threads, each taking the
  // next range, then helping the others (SharedEvaluations), with the same result whatever the
  // count. Each range in decreasing safe value (stable: ties keep the preference order).
  std::vector<std::pair<std::size_t, std::size_t>> ranges;  // distinct, in preference order
  for (const MetaAction action : kPreference) {
    if (std::find(ranges.begin(), ranges.end(), range[index_of(action)]) == ranges.end())
      ranges.push_back(range[index_of(action)]);
  }
  std::vector<std::vector<std::size_t>> orders(ranges.size());
  for (std::size_t r = 0; r < ranges.size(); ++r) {
    const auto [begin, end] = ranges[r];
    LPVBOX_DEMAND(begin < end);
    orders[r].resize(end - begin);
    std::iota(orders[r].begin(), orders[r].end(), begin);
    std::stable_sort(orders[r].begin(), orders[r].end(), [&](std::size_t a, std::size_t b) {
      return candidates[a].safe_value > candidates[b].safe_value;
    });
  }
  SharedEvaluations shared(candidates.size(), orders, compute);
  // The worst case of plan c for its search, counted once.
  const auto evaluate = [&](std::size_t c) {
    if (candidates[c].evaluated) return;
    candidates[c].evaluated = true;
    ++predicted;
    shared.obtain(c);
  };
  // Range r's best plan: the first safe one; when none is safe, the best of all. Helpers may
  // start on its later plans after this many unsafe ones.
  constexpr int kUnsafeBeforeHelp = 3;
  const auto search = [&](std::size_t r) {
    struct Ended {  // on every exit (helpers wait for every search to end)
      SharedEvaluations& shared;
      std::size_t r;
      ~Ended() { shared.mark_done(r); }
    } ended{shared, r};
    std::optional<std::size_t> best;
    int unsafe = 0;
    for (const std::size_t c : orders[r]) {
      if (!o.exhaustive && best && !candidates[c].evaluated && surely_worse(c, *best))
        continue;  // it cannot become the best: not predicted
      evaluate(c);
      // Ties: the earlier plan (depth first in preference order).
      if (!best || rank(candidates[c], candidates[*best]) ||
          (!rank(candidates[*best], candidates[c]) && c < *best))
        best = c;
      if (!o.exhaustive && candidates[c].crash_level > o.depth) break;
      if (++unsafe == kUnsafeBeforeHelp) shared.mark_hot(r);
    }
    return *best;
  };
  std::vector<std::size_t> best_of_range(ranges.size());
  on_threads(
      std::min<std::size_t>(static_cast<std::size_t>(o.threads), ranges.size()), ranges.size(),
      [&](std::size_t, std::size_t r) { best_of_range[r] = search(r); }, [&] { shared.help(); });
  std::array<std::size_t, 5> best_of{};
  for (const MetaAction action : kPreference) {
    const auto r =
        std::find(ranges.begin(), ranges.end(), range[index_of(action)]) - ranges.begin();
    best_of[index_of(action)] = best_of_range[static_cast<std::size_t>(r)];
  }
  if (o.exhaustive) {
    for (std::size_t c = 0; c < candidates.size(); ++c) evaluate(c);
  }

  PlanDecision decision;
  decision.t0 = snapshot.t0;
  std::optional<MetaAction> chosen;
  for (const MetaAction action : kPreference) {
    if (!chosen ||
        rank(candidates[best_of[index_of(action)]], candidates[best_of[index_of(*chosen)]]))
      chosen = action;
  }
  for (std::size_t a = 0; a < decision.action_values.size(); ++a) {
    const Candidate& best = candidates[best_of[a]];
    decision.action_values[a] = best.value;
    if (best.constraint) {
      ConstrainingBox constraint = *best.constraint;
      constraint.sequence.front() = static_cast<MetaAction>(a);  // the action, not its twin
      decision.constraints.push_back(std::move(constraint));
    }
  }
  Candidate& best = candidates[best_of[index_of(*chosen)]];
  decision.action = best.sequence.front();
  decision.sequence = best.sequence;
  decision.value = best.value;
  decision.safe = best.crash_level > o.depth;
  decision.plan = std::move(best.plan);
  decision.prediction = std::move(*best.prediction).complete_all();
  if (period_predictor) detail::overlay_period(decision.prediction, period_predictions[best.first]);
  decision.sequences = predicted.load();
  decision.distinct_plans = static_cast<long long>(candidates.size());
  decision.latency =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return decision;
}

PlannerOptions planner_options(const Scenario& scenario) {
  PlannerOptions options;
  options.prediction = prediction_options(scenario);
  options.prediction.horizon = options.depth * options.prediction.decision_period;
  return options;
}

}  // namespace lpvbox::highway
