"""Type stubs of sam's native module (crates/sam-py); import `sam`, not `sam._sam`."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, PathLike[str]]

__version__: str
DEFAULT_THRESHOLD_DEG: float

class InputError(ValueError):
    """Bad input; the message is the CLI's error line."""

    file: str
    """The file at fault (or the name given to `System.from_toml`)."""
    field: Optional[str]
    """The field, as a 1-based path naming the item, such as `bodies[2] (P).mass`; None when no single field is at fault."""
    reason: str
    """What is wrong."""

class WorkError(InputError):
    """A run refused before any work by the work estimate, as the CLI refuses it: more
    than 2e7 rows, or more than 1e8 steps forced by the fastest time scale. Pass
    `force=True` to insist (the CLI's `--force`). `field` is None."""

    rows: int
    """Rows the table would have (t_end / dt + 1)."""
    table_bytes: float
    """Its size, bytes (about)."""
    min_steps: float
    """Fewest integrator steps the model's fastest time scale allows."""

class IntegrationError(RuntimeError):
    """The integrator gave up."""

    t_s: float
    """Time reached, s."""
    reason: str

class System:
    """A spacecraft system read from a TOML file and checked, ready to integrate."""

    @staticmethod
    def from_file(path: _Path) -> System: ...
    @staticmethod
    def from_toml(text: str, name: str = "<string>") -> System: ...
    @property
    def title(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def date(self) -> Optional[str]: ...
    @property
    def coordinates(self) -> List[str]: ...
    @property
    def bodies(self) -> List[str]: ...
    @property
    def has_functions(self) -> bool: ...
    @property
    def integration(self) -> Dict[str, Union[float, str]]:
        """{"t_end": s, "dt": s, "rtol": ..., "atol": ..., "method": "auto"|"dop853"|"bdf"|"esdirk34"|"kvaerno5"}
        from the file."""
    def describe(self) -> str:
        """What `sam check` prints on stdout, its verdict line included."""
    def check_work(
        self,
        t_end: Optional[float] = None,
        dt: Optional[float] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        method: Optional[str] = None,
        force: bool = False,
    ) -> None:
        """`sam check`'s verdict: raises WorkError where run() would refuse the system."""
    def run(
        self,
        model: str = "linear",
        t_end: Optional[float] = None,
        dt: Optional[float] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        method: Optional[str] = None,
        force: bool = False,
    ) -> Run:
        """Integrates `model` ("linear" or "exact"); the GIL is released meanwhile. An
        absurd run raises `WorkError` before any work unless `force`."""
    def compare(
        self,
        threshold: float = 0.2,
        t_end: Optional[float] = None,
        dt: Optional[float] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        method: Optional[str] = None,
        force: bool = False,
    ) -> Comparison:
        """Both models and their differences, as `sam compare`; `force` as in `run`."""
    def stability(self, axis: Optional[int] = None, spin: Optional[float] = None) -> Stability:
        """Eigenvalues and a verdict per principal axis, as `sam stability`."""
    def stability_chart(
        self,
        vary: Union[str, Sequence[str]],
        axis: Optional[int] = None,
        spin: Optional[float] = None,
    ) -> "Chart":
        """A design chart, as `sam stability --vary`: each `vary` is "NAME=LO..HI:N[:log]"
        (a parameter of the file, or `spin`); one or two of them."""
    def report(
        self,
        output: _Path = "report",
        threshold: float = 0.2,
        t_end: Optional[float] = None,
        dt: Optional[float] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        method: Optional[str] = None,
        force: bool = False,
    ) -> "PathLike[str]":
        """Writes `sam report`'s page and tables into `output`; returns the page's path.
        The keywords are `sam report`'s options; `force` as in `run`."""

class Run:
    """The motion of one model: table, summary figures and plots."""

    @property
    def model(self) -> str: ...
    @property
    def title(self) -> str: ...
    @property
    def columns(self) -> List[str]: ...
    @property
    def table(self) -> Dict[str, npt.NDArray[np.float64]]:
        """{CSV column name: values}, in the CSV's order, exactly the CLI's numbers."""
    def to_pandas(self) -> Any:
        """The table as a pandas.DataFrame (needs pandas)."""
    def to_csv(self, path: Optional[_Path] = None) -> Optional[str]: ...
    @property
    def t_end_s(self) -> float: ...
    @property
    def alpha_initial_deg(self) -> float: ...
    @property
    def alpha_final_deg(self) -> float: ...
    @property
    def alpha_max_deg(self) -> float: ...
    @property
    def q_max_abs(self) -> Dict[str, float]: ...
    @property
    def q_max_time_s(self) -> Dict[str, float]: ...
    @property
    def h_mag_drift(self) -> float: ...
    @property
    def h_vector_drift(self) -> float: ...
    @property
    def eps_norm_drift(self) -> float: ...
    @property
    def energy_balance_drift(self) -> Optional[float]: ...
    @property
    def energy_dissipated_j(self) -> Optional[float]: ...
    @property
    def accepted_steps(self) -> int: ...
    @property
    def rejected_steps(self) -> int: ...
    @property
    def evaluations(self) -> int: ...
    @property
    def warnings(self) -> List[str]: ...
    def summary(self) -> str: ...
    def plot(self, path: _Path) -> None:
        """Draws the figure to a .png or .svg file (ValueError for other names)."""
    def __len__(self) -> int: ...

class Comparison:
    """Linear versus exact, as `sam compare`."""

    @property
    def linear(self) -> Run: ...
    @property
    def exact(self) -> Run: ...
    @property
    def max_dalpha_deg(self) -> float: ...
    @property
    def max_dalpha_time_s(self) -> float: ...
    @property
    def max_dq(self) -> Dict[str, float]: ...
    @property
    def max_dq_dot(self) -> Dict[str, float]: ...
    @property
    def threshold_deg(self) -> float: ...
    @property
    def first_exceed_s(self) -> Optional[float]: ...
    @property
    def initial_dalpha_deg(self) -> float: ...
    @property
    def trustworthy(self) -> bool: ...
    @property
    def verdict(self) -> str: ...
    def summary(self) -> str: ...
    def plot(self, path: _Path) -> None:
        """Draws the figure to a .png or .svg file (ValueError for other names)."""

class Sweep:
    """A checked design sweep or Monte Carlo over one system file (docs/sweep.md)."""

    @staticmethod
    def from_file(
        path: _Path,
        *,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        method: Optional[str] = None,
    ) -> Sweep:
        """Reads and checks a sweep file; `rtol`, `atol` and `method` override every case's
        settings, as `sam sweep --rtol --atol --method` (they join the hash)."""
    @staticmethod
    def from_toml(
        text: str,
        system_text: str,
        name: str = "<sweep>",
        system_name: str = "<system>",
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        method: Optional[str] = None,
    ) -> Sweep: ...
    def with_tolerances(
        self,
        *,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        method: Optional[str] = None,
    ) -> Sweep:
        """The same sweep with the given settings overridden for every case."""
    @property
    def file(self) -> str: ...
    @property
    def system_file(self) -> str: ...
    @property
    def hash(self) -> str: ...
    @property
    def variables(self) -> List[str]: ...
    @property
    def columns(self) -> List[str]: ...
    @property
    def header_line(self) -> str: ...
    def check_work(self, force: bool = False) -> None:
        """The sweep's work estimate, as `sam sweep` checks it: raises `WorkError` if absurd,
        unless `force`."""
    def run_lines(self, start: int, stop: int, force: bool = False) -> str:
        """Table lines of cases start..stop, on this thread, GIL released; `force` lifts each
        case's own work estimate and step budget."""
    def run_table(self, threads: Optional[int] = None, force: bool = False) -> str:
        """The whole table (CSV text, the bytes `sam sweep` writes), on rayon's threads."""
    def __len__(self) -> int: ...

class Stability:
    """The stability of the simple spins about the principal axes, as `sam stability`."""

    @property
    def spin_rad_s(self) -> float: ...
    @property
    def dissipation(self) -> bool: ...
    @property
    def exact_available(self) -> bool: ...
    @property
    def exact_absent(self) -> Optional[str]:
        """Why the exact model was not linearized (constants form, or more than 400
        coordinates), or None if it was."""
        ...
    @property
    def axes(self) -> List[Dict[str, Any]]:
        """Per axis: axis (1..3), moment_kgm2, kind, verdict (None: no simple spin, see
        reason), max_re_per_s, e_fold_s, modes (eigenvalue, frequency_rad_s, damping_ratio,
        label), exact_eigenvalues, linear_exact_difference."""
    @property
    def verdicts(self) -> Dict[str, Optional[str]]:
        """{"b1": "unstable", ...}."""
    def summary(self) -> str:
        """The report `sam stability` prints after the title."""

class Chart:
    """A stability design chart, as `sam stability --vary ... -o CHART.csv`."""

    @property
    def axis(self) -> int:
        """The axis analysed, 1..3 (b1, b2, b3)."""
    @property
    def varied(self) -> List[str]:
        """The names varied, in order (the last varies fastest)."""
    @property
    def table(self) -> Dict[str, npt.NDArray[Any]]:
        """The CSV's columns: the varied names, max_re (1/s), efold_s (s), verdict (str)."""
    def to_pandas(self) -> Any: ...
    def to_csv(self, path: Optional[_Path] = None) -> Optional[str]:
        """Writes the CLI's CSV to `path`, or returns its text."""
    def plot(self, path: _Path) -> None:
        """The chart's figure (line or heat map with the boundary), PNG or SVG."""
    def __len__(self) -> int: ...

def plot_tables(
    tables: Union[_Path, Sequence[_Path]],
    output: _Path,
    system: Optional[_Path] = None,
    title: Optional[str] = None,
) -> Optional[str]:
    """As `sam plot`: the tables (one path or a non-empty list) overlaid in one figure (PNG
    or SVG); `system` gives the coordinates' units. Returns `sam plot`'s warnings, one a
    line (tables of unrelated systems, values beyond the axes or not finite), or None."""
