#!/usr/bin/env python3
"""Extracts the Doxygen comments (///) of the C++ declarations the Python module binds into a
C++ header of string constants, so that the docstrings follow the C++ documentation.

    generate_docstrings.py INCLUDE_DIR OUTPUT_HEADER

Also imported by python/tests/test_docstrings.py, which checks that every extracted text appears
in the corresponding Python docstring.
"""

import re
import sys
from pathlib import Path

# name -> (header under include/lpvbox, regex of the declaration line, kind).
# kind "block": the /// lines right above the declaration; "trailing": its ///< comment.
ENTRIES = {
    "predict": ("prediction.hpp", r"^Prediction predict\(", "block"),
    "prediction": ("prediction.hpp", r"^struct Prediction \{", "block"),
    "prediction_t": ("prediction.hpp", r"Eigen::VectorXd t;", "trailing"),
    "prediction_lower": ("prediction.hpp", r"TimeSeries lower;", "trailing"),
    "prediction_transform": ("prediction.hpp", r"std::optional<MetzlerTransform> transform;",
                             "block"),
    "prediction_index_at": ("prediction.hpp", r"Eigen::Index index_at\(", "block"),
    "method_novel": ("prediction.hpp", r"^  novel,", "trailing"),
    "method_naive": ("prediction.hpp", r"^  naive,", "trailing"),
    "integrator_euler": ("prediction.hpp", r"^  euler,", "trailing"),
    "integrator_guaranteed": ("prediction.hpp", r"^  guaranteed,", "trailing"),
    "method_subdivision": ("prediction.hpp", r"^  subdivision,", "trailing"),
    "option_dt": ("prediction.hpp", r"std::optional<double> dt;", "trailing"),
    "option_horizon": ("prediction.hpp", r"std::optional<double> horizon;", "trailing"),
    "polytopic_predictor": ("predictor/polytopic_predictor.hpp", r"^class PolytopicPredictor",
                            "block"),
    "naive_predictor": ("predictor/naive_predictor.hpp", r"^class NaivePredictor", "block"),
    "system": ("model/lpv_system.hpp", r"^class LpvSystem \{", "block"),
    "system_constructor": ("model/lpv_system.hpp", r"^  LpvSystem\(UncertainDynamics", "block"),
    "system_defaults": ("model/lpv_system.hpp", r"^  double horizon = ", "block"),
    "dynamics": ("model/uncertain_dynamics.hpp", r"^class UncertainDynamics \{", "block"),
    "dynamics_polytope": ("model/uncertain_dynamics.hpp", r"static UncertainDynamics polytope\(",
                          "block"),
    "dynamics_affine": ("model/uncertain_dynamics.hpp", r"static UncertainDynamics affine\(",
                        "block"),
    "dynamics_interval": ("model/uncertain_dynamics.hpp", r"static UncertainDynamics interval\(",
                          "block"),
    "input_bounds": ("model/input_bounds.hpp", r"^class InputBounds \{", "block"),
    "input_piecewise_linear": ("model/input_bounds.hpp", r"static InputBounds piecewise_linear\(",
                               "block"),
    "transform": ("transform/metzler_transform.hpp",
                  r"^MetzlerTransform choose_metzler_transform\(", "block"),
    "transform_frame": ("transform/metzler_transform.hpp", r"^  RotatingFrame frame;", "block"),
    "transform_time_varying": ("transform/metzler_transform.hpp", r"bool is_time_varying\(\)",
                               "block"),
    "transform_result": ("transform/metzler_transform.hpp", r"^struct MetzlerTransform \{",
                         "block"),
    "transform_abscissa": ("transform/metzler_transform.hpp",
                           r"double symmetric_mode_abscissa = ", "block"),
    "certify": ("certificate/theorem1_certificate.hpp", r"^CertificationResult certify\(", "block"),
    "certification_result": ("certificate/theorem1_certificate.hpp",
                             r"^struct CertificationResult \{", "block"),
    "parse_model": ("io/model_reader.hpp", r"^LpvSystem parse_model\(", "block"),
    "read_model_file": ("io/model_reader.hpp", r"^LpvSystem read_model_file\(", "block"),
    "motivating_example": ("examples.hpp", r"^LpvSystem motivating_example\(", "block"),
    "numerical_error": ("errors.hpp", r"^class NumericalError ", "block"),
    "input_error": ("errors.hpp", r"^class InputError ", "block"),
    # The highway application (python/src/highway_module.cpp, issue 21).
    "highway_scenario": ("highway/traffic/scenario.hpp", r"^struct Scenario \{", "block"),
    "highway_parse_scenario": ("highway/traffic/scenario.hpp", r"Scenario parse_scenario\(",
                               "block"),
    "highway_read_scenario_file": ("highway/traffic/scenario.hpp",
                                   r"Scenario read_scenario_file\(", "block"),
    "highway_builtin_scenario": ("highway/traffic/scenarios.hpp",
                                 r"std::optional<Scenario> builtin_scenario\(", "block"),
    "highway_simulate": ("highway/episode/simulation.hpp", r"Episode simulate\(", "block"),
    "highway_episode": ("highway/episode/simulation.hpp", r"^struct Episode \{", "block"),
    "highway_episode_metrics": ("highway/episode/episode_metrics.hpp",
                                r"EpisodeMetrics episode_metrics\(", "block"),
    "highway_check_containment": ("highway/episode/containment.hpp",
                                  r"ContainmentReport check_containment\(", "block"),
    "highway_predict_traffic": ("highway/prediction/vehicle_predictor.hpp",
                                r"^TrafficPrediction predict_traffic\(", "block"),
    "highway_traffic_snapshot": ("highway/traffic/traffic_snapshot.hpp",
                                 r"^struct TrafficSnapshot \{", "block"),
    "highway_traffic_prediction": ("highway/traffic/traffic_snapshot.hpp",
                                   r"^struct TrafficPrediction \{", "block"),
    "highway_robust_planner": ("highway/planning/robust_planner.hpp", r"^class RobustPlanner \{",
                               "block"),
    "highway_planner_options": ("highway/planning/robust_planner.hpp",
                                r"^struct PlannerOptions \{", "block"),
    "highway_planner_decide": ("highway/planning/robust_planner.hpp", r"PlanDecision decide\(",
                               "block"),
}

# LaTeX of the headers, as plain text for a terminal.
LATEX = [  # longest first: \underline{x}_0 before \underline{x}
    (r"\dot{\underline{x}}", "d(x_lo)/dt"), (r"\dot{\overline{x}}", "d(x_hi)/dt"),
    (r"\dot{\underline z}", "d(z_lo)/dt"), (r"\dot{\overline z}", "d(z_hi)/dt"),
    (r"\underline{x}_0", "x0_lo"), (r"\overline{x}_0", "x0_hi"),
    (r"\underline{x}", "x_lo"), (r"\overline{x}", "x_hi"),
    (r"\underline{z}", "z_lo"), (r"\overline{z}", "z_hi"),
    (r"\underline z", "z_lo"), (r"\overline z", "z_hi"),
    (r"\underline{d}", "d_lo"), (r"\overline{d}", "d_hi"),
    (r"\underline{A}", "A_lo"), (r"\overline{A}", "A_hi"),
    (r"\dot x", "dx/dt"), (r"\begin{bmatrix}", "[["), (r"\end{bmatrix}", "]]"),
    (r"\\", "], ["), (" & ", ", "), (r"\dots", "..."), (r"\cdot", "."), (r"\min", "min"),
    (r"\le", "<="), (r"\ge", ">="), (r"\ne", "!="), (r"\in", "in"),
    (r"\theta", "theta"), (r"\Delta", "Delta"), (r"\Pi", "Pi"), (r"\lambda", "lambda"),
    (r"\alpha", "alpha"), (r"\sum", "sum"), (r"\pm", "+-"), (r"\to", "->"), (r"\mid", "|"),
    (r"\mathcal{A}", "A_cal"), (r"\mathrm{diag}", "diag"), (r"\top", "^T"),
    (r"\quad", "  "), (r"\,", " "), (r"\{", "{"), (r"\}", "}"),
]


def latex_to_text(math):
    for command, text in LATEX:
        math = math.replace(command, text)
    return re.sub(r"\s+", " ", math).strip()


def comment_to_text(lines):
    text = "\n".join(lines)
    text = re.sub(r"\\f\[(.*?)\\f\]", lambda m: "\n\n    " + latex_to_text(m.group(1)) + "\n\n",
                  text, flags=re.S)
    text = re.sub(r"\\f\$(.*?)\\f\$", lambda m: latex_to_text(m.group(1)), text, flags=re.S)
    text = re.sub(r"@throws\s+", "Raises: ", text)
    text = text.replace("InputError", "ValueError (InputError)")
    text = re.sub(r"\n{3,}", "\n\n", text)
    return "\n".join(line.rstrip() for line in text.strip().splitlines())


def extract(include_dir, name):
    header, pattern, kind = ENTRIES[name]
    lines = (Path(include_dir) / "lpvbox" / header).read_text(encoding="utf-8").splitlines()
    for index, line in enumerate(lines):
        if not re.search(pattern, line):
            continue
        if kind == "trailing":
            return comment_to_text([line.split("///<", 1)[1].strip()])
        block = []
        for above in reversed(lines[:index]):
            stripped = above.strip()
            if not stripped.startswith("///"):
                break
            block.append(stripped[3:].removeprefix(" "))
        if not block:
            raise SystemExit(f"generate_docstrings: no /// comment above '{pattern}' in {header}")
        return comment_to_text(list(reversed(block)))
    raise SystemExit(f"generate_docstrings: '{pattern}' not found in {header}")


def extract_all(include_dir):
    return {name: extract(include_dir, name) for name in ENTRIES}


def main():
    include_dir, output = sys.argv[1], Path(sys.argv[2])
    parts = ["// Generated by python/tools/generate_docstrings.py from the /// comments of",
             "// include/lpvbox; do not edit.", "#pragma once", "", "namespace lpvbox_docs {"]
    for name, text in extract_all(include_dir).items():
        if ")doc\"" in text:
            raise SystemExit(f"generate_docstrings: {name} contains the raw-string delimiter")
        parts.append(f'inline constexpr const char* {name} = R"doc({text})doc";')
    parts += ["}  // namespace lpvbox_docs", ""]
    content = "\n".join(parts)
    if not output.exists() or output.read_text(encoding="utf-8") != content:
        output.parent.mkdir(parents=True, exist_ok=True)
        output.write_text(content, encoding="utf-8")


if __name__ == "__main__":
    main()
