#include <lpvbox/errors.hpp>
#include <lpvbox/highway/prediction/traffic_predictor.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>

#include "traffic_setup.hpp"

#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

namespace lpvbox::highway {

// At construction every vehicle is predicted as if the ego were nobody's front vehicle (the
// "base" prediction). For a plan, predict_traffic's choice of candidate fronts is replayed: a
// vehicle whose candidates include neither the ego nor a vehicle that depends on the plan gets
// exactly the candidates, and so the inputs, of the base run, so its base boxes are what
// predict_traffic returns for it; only the others are predicted again. A vehicle the ego may
// overtake (behind it at t0, in one of its lanes) runs predict_traffic's fixed point
// (detail::overtaking_fixed_point) from the base track: it depends on the plan only when the
// plan's x tube reaches the base lower bound at some step, and is then predicted again too.
struct TrafficPredictor::State {
  TrafficSnapshot snapshot;
  HighwayPredictionOptions options;
  detail::TrafficSetup setup;
  std::vector<LongitudinalTrack> base_tracks;
  // The base tracks of the LPV form (lag 0), from which a plan's overtaking fixed point starts
  // (the same as base_tracks without bicycle_remainders).
  std::vector<LongitudinalTrack> base_lpv_tracks;
  // The base boxes: with bicycle_remainders computed with the base tracks (a track's lag comes
  // from its lateral prediction); otherwise when a plan first needs them (lateral_reach: a far
  // vehicle's are never needed), once per vehicle whatever the threads.
  std::vector<std::optional<detail::VehicleBoxes>> base_boxes;
  std::unique_ptr<std::once_flag[]> base_once;
  // Set-ups shared by the calls (Phi, changes of coordinates, lateral pieces): pure
  // memoisation, so which cache a call uses changes nothing but its cost. One per concurrent
  // caller, kept for the predictor's life (a planner's threads each warm their own); the first
  // is the constructor's.
  struct CacheSlot {
    std::mutex busy;
    detail::HighwayCache cache{true};  // the plans of a decision see the same lateral pieces again
  };
  static constexpr std::size_t max_slots = 8;  // beyond: a fresh cache per call
  std::mutex slots_mutex;
  std::vector<std::unique_ptr<CacheSlot>> slots;
  /// A free slot's cache, held until the lease goes.
  struct CacheLease {
    std::unique_lock<std::mutex> hold;
    std::optional<detail::HighwayCache> own;
    detail::HighwayCache* cache = nullptr;
  };
  CacheLease lease() {
    CacheLease out;
    const std::lock_guard<std::mutex> guard(slots_mutex);
    for (const std::unique_ptr<CacheSlot>& slot : slots) {
      std::unique_lock<std::mutex> hold(slot->busy, std::try_to_lock);
      if (hold.owns_lock()) {
        out.hold = std::move(hold);
        out.cache = &slot->cache;
        return out;
      }
    }
    if (slots.size() < max_slots) {
      slots.push_back(std::make_unique<CacheSlot>());
      out.hold = std::unique_lock<std::mutex>(slots.back()->busy);
      out.cache = &slots.back()->cache;
    } else {
      out.cache = &out.own.emplace();
    }
    return out;
  }
};

TrafficPredictor::TrafficPredictor(TrafficSnapshot snapshot, HighwayPredictionOptions options)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.snapshot = std::move(snapshot);
  s.options = options;
  s.setup = detail::traffic_setup(s.snapshot, s.options);
  if (s.options.bicycle_period > 0.0 && !s.options.bicycle_remainders) {
    throw InputError(
        "bicycle_period: expected 0 for a TrafficPredictor (two predictors, one "
        "with the remainders over the period, as RobustPlanner does), got " +
        std::to_string(s.options.bicycle_period));
  }
  if (s.snapshot.ego.states.empty()) {
    throw InputError("ego.states: expected the ego's state at t0, got no state");
  }
  const std::size_t n = s.snapshot.vehicles.size();
  State::CacheLease lease = s.lease();
  detail::HighwayCache& cache = *lease.cache;
  s.base_tracks.resize(n);
  s.base_lpv_tracks.resize(n);
  s.base_boxes.resize(n);
  s.base_once = std::make_unique<std::once_flag[]>(n);
  for (std::size_t rank = 0; rank < n; ++rank) {
    const std::size_t i = s.setup.order[rank];
    std::vector<const LongitudinalTrack*> fronts;
    for (const std::size_t j : detail::candidate_fronts(s.snapshot, s.setup, rank, nullptr)) {
      fronts.push_back(&s.base_tracks[j]);
    }
    s.base_lpv_tracks[i] =
        detail::vehicle_track(s.snapshot, s.setup, i, fronts, nullptr, s.options, cache);
    s.base_tracks[i] = s.base_lpv_tracks[i];
    if (s.options.bicycle_remainders) {
      s.base_boxes[i] = detail::bicycle_vehicle(s.snapshot, s.setup, i, fronts, nullptr,
                                                s.base_tracks[i], s.options, cache);
    }
  }
}

TrafficPredictor::~TrafficPredictor() = default;
TrafficPredictor::TrafficPredictor(TrafficPredictor&&) noexcept = default;
TrafficPredictor& TrafficPredictor::operator=(TrafficPredictor&&) noexcept = default;

namespace {

/// Whether the x boxes of `track` are, at every step, more than `reach` away from the ego's.
bool far_from(const LongitudinalTrack& track, const LongitudinalTrack& ego, double reach) {
  for (std::size_t k = 0; k < track.x.size(); ++k) {
    const bool apart = ego.x[k][1] + reach < track.x[k][0] || track.x[k][1] + reach < ego.x[k][0];
    if (!apart) return false;  // (NaN: not apart)
  }
  return true;
}

/// The boxes of a vehicle not predicted laterally: the track's x and v, any y and heading.
detail::VehicleBoxes unpredicted_laterally(const LongitudinalTrack& track) {
  detail::VehicleBoxes out;
  out.boxes.reserve(track.x.size());  // (not resize: no zero fill before the rows, per plan)
  for (std::size_t k = 0; k < track.x.size(); ++k) {
    out.boxes.push_back(StateBox{
        track.x[k], {-INFINITY, INFINITY}, track.v[k], {-std::numbers::pi, std::numbers::pi}});
  }
  return out;
}

}  // namespace

TrafficPrediction TrafficPredictor::predict(const EgoPlan& plan, double lateral_reach) const {
  return predict_vehicles(plan, lateral_reach, Scope::every_vehicle);
}

TrafficPrediction TrafficPredictor::predict_independent(const EgoPlan& plan,
                                                        double lateral_reach) const {
  return predict_vehicles(plan, lateral_reach, Scope::independent_only);
}

DeferredPrediction TrafficPredictor::predict_deferred(const EgoPlan& plan,
                                                      double lateral_reach) const {
  DeferredPrediction out;
  out.state_ = state_.get();
  out.prediction_ = predict_vehicles(plan, lateral_reach, Scope::deferred_lateral, &out);
  return out;
}

void TrafficPredictor::complete_lateral(State& s, std::size_t vehicle,
                                        const LongitudinalTrack& track,
                                        TrafficPrediction& prediction) {
  State::CacheLease lease = s.lease();
  detail::HighwayCache& cache = *lease.cache;
  detail::VehicleBoxes boxes =
      detail::lpv_boxes(s.snapshot, s.setup, vehicle, track, s.options, cache);
  prediction.boxes[vehicle] = std::move(boxes.boxes);
  prediction.modes[vehicle] = std::move(boxes.modes);
}

void DeferredPrediction::complete(std::size_t vehicle) {
  if (!pending(vehicle)) return;
  if (pending_[vehicle] == far) {
    const LongitudinalTrack& track =
        far_base_[vehicle] != nullptr ? *far_base_[vehicle] : tracks_[vehicle];
    detail::VehicleBoxes boxes = unpredicted_laterally(track);
    prediction_.boxes[vehicle] = std::move(boxes.boxes);
  } else {
    TrafficPredictor::complete_lateral(*state_, vehicle, tracks_[vehicle], prediction_);
  }
  pending_[vehicle] = 0;
  tracks_[vehicle] = {};
}

TrafficPrediction DeferredPrediction::complete_all() && {
  for (std::size_t i = 0; i < pending_.size(); ++i) complete(i);
  return std::move(prediction_);
}

TrafficPrediction TrafficPredictor::predict_vehicles(const EgoPlan& plan, double lateral_reach,
                                                     Scope scope,
                                                     DeferredPrediction* deferred) const {
  const bool independent_only = scope == Scope::independent_only;
  // With the remainders a vehicle's lateral prediction lags its track: made at once.
  const bool defer = scope == Scope::deferred_lateral && !state_->options.bicycle_remainders;
  LPVBOX_DEMAND(scope != Scope::deferred_lateral || deferred != nullptr);
  const State& s = *state_;
  const VehicleState& start = s.snapshot.ego.states.front();
  if (plan.states.empty() || plan.states.front().x != start.x || plan.states.front().y != start.y ||
      plan.states.front().v != start.v || plan.states.front().heading != start.heading) {
    throw InputError("plan.states[0]: expected the snapshot's ego state at t0 (x " + std::to_string(start.x) +
                     ", y " + std::to_string(start.y) + ", v " + std::to_string(start.v) + "), got " +
                     (plan.states.empty() ? std::string("no state") : "x " + std::to_string(plan.states.front().x) +
                      ", y " + std::to_string(plan.states.front().y) + ", v " + std::to_string(plan.states.front().v)));
  }
  const detail::EgoFront ego = detail::ego_front(s.snapshot, plan, s.setup.steps, s.options);
  State::CacheLease lease = state_->lease();
  detail::HighwayCache& cache = *lease.cache;

  const std::size_t n = s.snapshot.vehicles.size();
  // Tracks of the plan-dependent vehicles (with independent_only: an empty one, a mark).
  std::vector<std::optional<LongitudinalTrack>> replanned(n);
  TrafficPrediction out;
  out.t0 = s.snapshot.t0;
  out.dt = s.options.dt;
  out.ids.resize(n);
  out.boxes.resize(n);
  out.modes.resize(n);
  const auto put = [&](std::size_t i, detail::VehicleBoxes boxes) {
    out.boxes[i] = std::move(boxes.boxes);
    out.modes[i] = std::move(boxes.modes);
  };
  // Vehicle i's final track (in `track`) and boxes, predicted again for this plan (from
  // `without_ego`, its base track of the LPV form, when its fronts are the base run's): none
  // laterally when it is far from the plan (with the remainders its lateral prediction still
  // gives its lag).
  if (defer) {
    deferred->pending_.assign(n, 0);
    deferred->tracks_.resize(n);
    deferred->far_base_.assign(n, nullptr);
  }
  const auto predict_again = [&](std::size_t i, const std::vector<const LongitudinalTrack*>& fronts,
                                 bool overtake, LongitudinalTrack& track,
                                 const LongitudinalTrack* without_ego = nullptr) {
    const detail::EgoFront* overtaking = overtake ? &ego : nullptr;
    track = detail::vehicle_track(s.snapshot, s.setup, i, fronts, overtaking, s.options, cache, {},
                                  without_ego);
    if (!s.options.bicycle_remainders && far_from(track, ego.track, lateral_reach)) {
      if (defer) {  // (no rows until completed)
        deferred->pending_[i] = DeferredPrediction::far;
        deferred->tracks_[i] = track;
        return detail::VehicleBoxes{};
      }
      return unpredicted_laterally(track);  // (the LPV form: no lag, so no lateral run)
    }
    if (defer) {  // (the LPV form: the track is final)
      deferred->pending_[i] = DeferredPrediction::lateral;
      deferred->tracks_[i] = track;
      return unpredicted_laterally(track);
    }
    detail::VehicleBoxes boxes =
        detail::bicycle_vehicle(s.snapshot, s.setup, i, fronts, overtaking, track, s.options, cache);
    if (far_from(track, ego.track, lateral_reach)) return unpredicted_laterally(track);
    return boxes;
  };
  for (std::size_t rank = 0; rank < n; ++rank) {
    const std::size_t i = s.setup.order[rank];
    out.ids[i] = s.snapshot.vehicles[i].id;
    const std::vector<std::size_t> candidates = detail::candidate_fronts(s.snapshot, s.setup, rank, &ego);
    bool depends = false;
    std::vector<const LongitudinalTrack*> fronts;
    for (const std::size_t j : candidates) {
      if (j == n) {
        fronts.push_back(&ego.track);
        depends = true;
      } else if (replanned[j]) {
        fronts.push_back(&*replanned[j]);
        depends = true;
      } else {
        fronts.push_back(&s.base_tracks[j]);
      }
    }
    const bool may_overtake = detail::ego_may_overtake(s.snapshot, s.setup, i, ego);
    if (!depends) {
      std::vector<char> probe(static_cast<std::size_t>(s.setup.steps), 0);
      if (may_overtake && detail::grow_ego_presence(ego, s.setup.lanes[i], s.base_tracks[i], probe)) {
        if (independent_only) {
          replanned[i].emplace();
          continue;
        }
        put(i, predict_again(i, fronts, true, replanned[i].emplace(), &s.base_lpv_tracks[i]));
      } else if (far_from(s.base_tracks[i], ego.track, lateral_reach)) {
        if (defer) {  // (no rows until completed)
          deferred->pending_[i] = DeferredPrediction::far;
          deferred->far_base_[i] = &s.base_tracks[i];
        } else {
          put(i, unpredicted_laterally(s.base_tracks[i]));
        }
      } else {
        std::call_once(s.base_once[i], [&] {
          if (!s.base_boxes[i]) {  // (with bicycle_remainders: made by the constructor)
            state_->base_boxes[i] =
                detail::lpv_boxes(s.snapshot, s.setup, i, s.base_tracks[i], s.options, cache);
          }
        });
        put(i, *s.base_boxes[i]);
      }
      continue;
    }
    if (independent_only) {
      replanned[i].emplace();
      continue;
    }
    put(i, predict_again(i, fronts, may_overtake, replanned[i].emplace()));
  }
  return out;
}

const TrafficSnapshot& TrafficPredictor::snapshot() const { return state_->snapshot; }
const HighwayPredictionOptions& TrafficPredictor::options() const { return state_->options; }

}  // namespace lpvbox::highway
