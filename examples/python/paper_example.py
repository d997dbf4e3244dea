"""The paper's example from Python: load it, run both models, plot alpha(t).

Roth & Kane (1976), "Example": a spacecraft spinning about its minor axis with a passive
nutation damper. The damper makes the spin unstable: alpha, the angle between b1 and the
angular momentum, grows from 13.86 deg to about 83 deg over 2000 s (the paper's Fig. 2).

Run from anywhere, after `pip install ./python`:

    python examples/python/paper_example.py [--plot alpha.png]

It prints both models' summaries and the linear-versus-exact verdict; with Matplotlib
installed it draws alpha(t) of both models to alpha.png (or the file given).
"""

import argparse
from pathlib import Path

import sam

HERE = Path(__file__).resolve().parent
PAPER_EXAMPLE = HERE.parent / "nutation_damper.toml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", default="alpha.png", help="image to draw (needs Matplotlib)")
    args = parser.parse_args()

    system = sam.System.from_file(PAPER_EXAMPLE)
    print(system)

    # Both models on the same grid, and how far they differ (as `sam compare`).
    comparison = system.compare()
    for run in (comparison.linear, comparison.exact):
        print()
        print(run)
        print(run.summary(), end="")
    print()
    print(comparison.summary(), end="")

    linear = comparison.linear.table  # dict of NumPy arrays, the CSV's columns
    exact = comparison.exact.table
    print(
        f"\nalpha(2000 s): linear {linear['alpha_deg'][-1]:.4f} deg, "
        f"exact {exact['alpha_deg'][-1]:.4f} deg"
    )

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("Matplotlib is not installed: no plot (pip install matplotlib)")
        return
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(linear["t"], linear["alpha_deg"], label="linear model (SAM)")
    ax.plot(exact["t"], exact["alpha_deg"], "--", label="exact model")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("alpha (deg)")
    ax.set_title(system.title)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.plot, dpi=120)
    print(f"plot: {args.plot}")


if __name__ == "__main__":
    main()
