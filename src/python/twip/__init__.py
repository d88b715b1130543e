"""twip from Python: the two-wheeled inverted pendulum library with NumPy arrays.

The compiled part (twip._twip, pybind11) exposes the C++ library: robot parameters, models,
linearization and trim, SLICOT control design, controllers (every kind of the kind table via
twip.Controller(type, **keys), typed wrappers, Python callables), the simulation loop and
experiment files. twip._results reads an experiment's output folder back (load_results).
Conventions (state order, signs, units, CSV columns): docs/conventions.md; the API:
docs/python.md. The namespace holds twip's names only (__all__).
"""
from ._twip import __version__  # twip --version's string
from ._twip import (
    Controller,
    InputError,
    Interrupted,
    Linearization,
    LqrResult,
    LyapunovResult,
    ModelOptions,
    PythonController,
    RobotParams,
    BatchResult,
    SimulationError,
    SimulationResult,
    Trim,
    bode,
    compare,
    controller_keys,
    controller_kinds,
    ctrb_rank,
    discretize_zoh,
    identify,
    input_names,
    linearize,
    lqr,
    lyap,
    margins,
    model_names,
    obsv_rank,
    place,
    place_decoupled,
    roa_certify,
    roa_rays,
    roa_slice,
    roa_volume,
    robust_margin,
    run_experiment,
    simulate,
    simulate_many,
    state_names,
    trim,
    view,
)
from ._controllers import LQR, Gains, PISMC, PolePlacement
from ._results import Results, Table, load_results, read_csv

__all__ = [
    "BatchResult", "Controller", "Gains", "InputError", "Interrupted", "LQR", "Linearization", "LqrResult",
    "LyapunovResult", "ModelOptions", "PISMC", "PolePlacement", "PythonController",
    "RobotParams", "Results", "SimulationError", "SimulationResult", "Table", "Trim",
    "bode", "compare", "controller_keys", "controller_kinds", "ctrb_rank", "discretize_zoh", "identify", "input_names", "linearize",
    "load_results", "lqr", "lyap", "margins", "model_names", "obsv_rank", "place", "place_decoupled",
    "roa_certify", "roa_rays", "roa_slice", "roa_volume", "robust_margin",
    "read_csv", "run_experiment", "simulate", "simulate_many", "state_names", "trim", "view",
]
