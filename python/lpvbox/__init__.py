"""lpvbox: guaranteed interval predictions for uncertain LPV systems.

After Leurent, Efimov, Raissi and Perruquetti, "Interval prediction for continuous-time systems
with parametric uncertainties" (CDC 2019). For dx/dt = A(theta(t)) (x - x_c) + B d(t) with
theta(t) in Pi unmeasured, d(t) in [d_lo(t), d_hi(t)] and x(0) in [x0_lo, x0_hi], predict()
returns bounds lower[k] <= x(t_k) <= upper[k] as NumPy arrays (times in seconds).

    import lpvbox
    system = lpvbox.load_model("examples/models/motivating-example.json")
    p = lpvbox.predict(system, method="novel", dt=0.01, horizon=1.0)  # guaranteed
    p.t, p.lower, p.upper

Bad input raises ValueError with the command line's message; a numerical failure raises
lpvbox.NumericalError (a RuntimeError).
"""

from ._lpvbox import (
    Certification,
    NumericalError,
    Prediction,
    System,
    Transform,
    __version__,
    certify,
    intersection_bases,
    load_model,
    motivating_example,
    parse_model,
    predict,
    transform,
)

__all__ = [
    "Certification",
    "NumericalError",
    "Prediction",
    "System",
    "Transform",
    "__version__",
    "certify",
    "intersection_bases",
    "load_model",
    "motivating_example",
    "parse_model",
    "predict",
    "transform",
]
