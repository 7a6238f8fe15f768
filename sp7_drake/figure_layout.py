"""Report figures laid out by margins in inches.

matplotlib's tight_layout measures every label by drawing the figure once more before it is
saved, which costs as much as the save itself (about 2 s of the 5 s of `sp7 mca`). The report
figures have fixed sizes and labels of known length, so fixed margins do the same job.
"""

from __future__ import annotations

from matplotlib.figure import Figure


def fixed_layout(fig: Figure, *, left: float = 0.85, right: float = 0.25, top: float = 0.5,
                 bottom: float = 0.55, hspace: float = 0.25, wspace: float = 0.22) -> None:
    """Place fig's subplots with margins left, right, top, bottom [in] from the figure's edges
    and gaps hspace, wspace between them (fractions of the mean axes height and width, as
    Figure.subplots_adjust takes them)."""
    width, height = fig.get_size_inches()
    fig.subplots_adjust(left=left / width, right=1.0 - right / width, top=1.0 - top / height,
                        bottom=bottom / height, hspace=hspace, wspace=wspace)
