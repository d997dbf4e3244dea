"""sam: attitude motions of torque-free, deformable spacecraft, from Python.

A revival of Roth & Kane's SAM (1976). Describe a spacecraft of rigid bodies and particles
joined by springs and dampers once, in a TOML file, then::

    import sam
    system = sam.System.from_file("examples/nutation_damper.toml")
    run = system.run()                      # SAM's linearized model; model="exact" too
    run.alpha_final_deg, run.q_max_abs      # the summary figures
    run.table["alpha_deg"]                  # NumPy arrays keyed by the CSV's columns
    df = run.to_pandas()                    # the same as a DataFrame
    c = system.compare()                    # linear versus exact, with a verdict
    print(c.verdict)
    system.stability().verdicts             # as `sam stability`: {"b1": "unstable", ...}
    chart = system.stability_chart(["sigma=16.68..166.8:20:log", "mu=33.36..333.6:20:log"])
    chart.to_pandas(); chart.plot("chart.png")                   # as `sam stability --vary`
    sam.plot_tables(["linear.csv", "exact.csv"], "both.png")     # as `sam plot`
    df = sam.sweep("examples/sweep_damper_grid.toml")            # as `sam sweep`
    df = sam.sweep("examples/sweep_damper_grid.toml", client)    # on a Dask cluster

All the work is done by the Rust library (the ``sam`` crate); the GIL is released while
integrating, so threads run cases in parallel. Bad input raises :class:`InputError`
(a ``ValueError``) naming the file, the field and the problem, exactly as the CLI does;
a run the work estimate finds absurd raises :class:`WorkError` (an ``InputError``) before
any work, unless ``force=True`` (the CLI's ``--force``).
"""

from ._sam import (
    DEFAULT_THRESHOLD_DEG,
    Chart,
    Comparison,
    InputError,
    IntegrationError,
    Run,
    Stability,
    Sweep,
    System,
    WorkError,
    __version__,
    plot_tables,
)
from ._sweep import read_table, sweep, sweep_table

__all__ = [
    "DEFAULT_THRESHOLD_DEG",
    "Chart",
    "Comparison",
    "InputError",
    "IntegrationError",
    "Run",
    "Stability",
    "Sweep",
    "System",
    "WorkError",
    "__version__",
    "plot_tables",
    "read_table",
    "sweep",
    "sweep_table",
]
