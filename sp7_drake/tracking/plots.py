"""Empirical CDFs of error samples, like the thesis's Figs. 4.9-4.18 (matplotlib, headless).

The figure is returned; the caller saves and closes it.
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.figure  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# The thesis's line styles per device; other names take the default colour cycle.
DEVICE_STYLES = {
    "tracker": {"color": "tab:red", "linestyle": "-"},
    "controller": {"color": "tab:green", "linestyle": "--"},
    "hmd": {"color": "tab:blue", "linestyle": "-."},
}
_LIMIT_COLORS = ("0.2", "0.5", "tab:purple", "tab:brown")
_MAX_STEPS = 20000


def ecdf(sample) -> tuple[np.ndarray, np.ndarray]:
    """The empirical CDF of a 1-D sample as step vertices (x, F) for ``where="post"``,
    starting at (min, 0) and ending at (max, 1)."""
    x = np.sort(np.asarray(sample, dtype=np.float64).ravel())
    n = x.size
    if n == 0 or not np.all(np.isfinite(x)):
        raise ValueError("a CDF needs a non-empty sample of finite values")
    rank = np.arange(1, n + 1)
    if n > _MAX_STEPS:
        # A million steps draw slowly and look the same as this many (1/_MAX_STEPS in F).
        rank = np.unique(np.linspace(1, n, _MAX_STEPS).round().astype(np.int64))
    return np.r_[x[0], x[rank - 1]], np.r_[0.0, rank / n]


def cdf_figure(series: dict[str, np.ndarray], xlabel: str, title: str,
               limits: dict[str, float] | None = None,
               x_max: float | None = None) -> matplotlib.figure.Figure:
    """Empirical CDFs (steps, "Cumulative probability" 0..1) of named error samples.

    Args:
        series: name -> 1-D error sample, already in display units (mm, deg); the names
            tracker, controller and hmd get the thesis's styles.
        xlabel, title: axis label (with the unit) and figure title.
        limits: name -> value of vertical dashed lines, e.g. {"delta_avg": 1.0, "delta_max": 10.0}.
        x_max: right end of the x axis (the thesis stops at delta_max), or None for the data.
    """
    if not series:
        raise ValueError("series is empty: nothing to plot")
    fig, ax = plt.subplots(figsize=(8, 5))
    for name, sample in series.items():
        try:
            x, f = ecdf(sample)
        except ValueError as e:
            plt.close(fig)
            raise ValueError(f"series {name!r}: {e}") from None
        ax.step(x, f, where="post", label=name, lw=1.4,
                **DEVICE_STYLES.get(str(name).lower(), {}))
    for i, (name, value) in enumerate((limits or {}).items()):
        ax.axvline(value, color=_LIMIT_COLORS[i % len(_LIMIT_COLORS)], linestyle="--",
                   lw=1.2, label=f"{name} = {value:g}")
    if x_max is not None:
        ax.set_xlim(0.0, x_max)
    else:
        ax.set_xlim(left=0.0)
    ax.set_ylim(0.0, 1.0)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("Cumulative probability")
    ax.set_title(title)
    ax.grid(True, alpha=0.4)
    ax.legend(loc="lower right")
    fig.tight_layout()
    return fig
