#include <lpvbox/highway/prediction/prediction_workspace.hpp>

#include "highway_cache.hpp"

namespace lpvbox::highway {

PredictionWorkspace::PredictionWorkspace(bool keep_lateral_pieces)
    : impl_(std::make_unique<Impl>(keep_lateral_pieces)) {}
PredictionWorkspace::~PredictionWorkspace() = default;
PredictionWorkspace::PredictionWorkspace(PredictionWorkspace&&) noexcept = default;
PredictionWorkspace& PredictionWorkspace::operator=(PredictionWorkspace&&) noexcept = default;

}  // namespace lpvbox::highway
