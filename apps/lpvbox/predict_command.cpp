#include "commands.hpp"
#include "plots.hpp"
#include "prediction_flags.hpp"

#include <lpvbox/certificate/theorem1_certificate.hpp>
#include <lpvbox/errors.hpp>
#include <lpvbox/io/atomic_file.hpp>
#include <lpvbox/io/model_reader.hpp>
#include <lpvbox/io/prediction_writer.hpp>
#include <lpvbox/prediction.hpp>

#include <iostream>
#include <memory>
#include <string>

namespace lpvbox::cli {
namespace {

struct PredictArguments {
  std::string model;
  PredictionFlags flags;
  std::string format = "json";
  std::string output;
  std::string plot;
  bool require_certificate = false;
};

int run_predict(const PredictArguments& args) {
  const PredictionOptions options = args.flags.to_options();
  const LpvSystem system = io::read_model_file(args.model);
  if (args.require_certificate) {
    // Theorem 1 is about the novel predictor; the naive one has no such certificate.
    if (options.method != Method::novel) {
      throw InputError("--require-certificate: expected --method novel (Theorem 1 certifies "
                       "the novel predictor), got --method " + args.flags.method);
    }
    CertifyOptions certify_options;
    certify_options.transform = options.transform;
    const CertificationResult certificate = certify(system, certify_options);
    if (!certificate.feasible) {
      std::cerr << "lpvbox: predict: " << args.model
                << " has no Theorem 1 certificate, refusing to predict (--require-certificate): "
                << certificate.diagnosis << "\n";
      return 1;
    }
  }
  const Prediction prediction = predict(system, options);
  const std::string text = args.format == "csv" ? io::prediction_to_csv(prediction)
                                                : io::prediction_to_json(prediction);
  if (!args.plot.empty()) {
    io::PlotSpec spec;
    spec.title = prediction.name + ": " + method_label(prediction) + ", " +
                 std::string(to_string(prediction.integrator)) + ", dt = " +
                 std::to_string(prediction.dt).substr(0, 6) + " s";
    spec.state_names = prediction.state_names;
    spec.series.push_back(plot_series(prediction));
    write_plot(args.plot, spec);
  }
  if (args.output.empty()) {
    std::cout << text;
  } else {
    io::write_file_atomically(args.output, text);
  }
  return 0;
}

}  // namespace

Command add_predict_command(CLI::App& app) {
  auto args = std::make_shared<PredictArguments>();
  CLI::App* sub = app.add_subcommand(
      "predict", "Interval bounds lower[k] <= x(t_k) <= upper[k] of every trajectory of MODEL");
  sub->add_option("MODEL", args->model, "model file (JSON, spec/model-format.md)")->required();
  args->flags.add_to(*sub);
  sub->add_option("--format", args->format, "output format")
      ->check(CLI::IsMember({"json", "csv"}))
      ->capture_default_str();
  sub->add_option("--output", args->output, "output file (default: standard output)");
  sub->add_option("--plot", args->plot, "also write a plot of the bounds (.svg)");
  sub->add_flag("--require-certificate", args->require_certificate,
                "refuse (exit 1) unless Theorem 1 certifies the predictor (see certify)");
  return [args] { return run_predict(*args); };
}

}  // namespace lpvbox::cli
