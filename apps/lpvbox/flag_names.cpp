#include "flag_names.hpp"

#include <lpvbox/message_names.hpp>

#include <array>

namespace lpvbox::cli {
namespace {

// Every option field that a command sets from a flag (prediction_flags.cpp, highway_command.cpp,
// validate_command.cpp). A field without a flag (ValidationOptions::tolerance, the highway's
// dt from the scenario file) keeps its library name.
constexpr std::array<FrontEndName, 13> kFlagNames{{
    {"PredictionOptions::method", "--method"},
    {"PredictionOptions::integrator", "--integrator"},
    {"PredictionOptions::aggregation", "--aggregation"},
    {"PredictionOptions::dt", "--dt"},
    {"PredictionOptions::horizon", "--horizon"},
    {"PredictionOptions::split", "--split"},
    {"PredictionOptions::coordinates", "--coordinates"},
    {"HighwayPredictionOptions::method", "--predictor"},
    {"HighwayPredictionOptions::horizon", "--horizon"},
    {"HighwayPredictionOptions::lane_model", "--lane-model"},
    {"ValidationOptions::runs", "--runs"},
    {"ValidationOptions::seed", "--seed"},
    {"ValidationOptions::interior_points", "--interior-points"},
}};

}  // namespace

std::string with_flag_names(std::string_view message) {
  return rename_in_message(message, kFlagNames);
}

}  // namespace lpvbox::cli
