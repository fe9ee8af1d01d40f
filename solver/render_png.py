"""The escape map as PNG, via matplotlib (imported only here)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from solver.partition import Partition
from solver.render import COLOURS

__all__ = ["escape_map_png"]


def escape_map_png(columns: Sequence[tuple[Any, Partition]], path: str, *,
                   title: str = "escape map") -> None:
    """Each column is an exact partition at one slope; colours as in :data:`COLOURS`."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch, Rectangle

    fig, ax = plt.subplots(figsize=(8, 5), dpi=120)
    slopes = [float(s) for s, _ in columns]
    step = (slopes[-1] - slopes[0]) / max(len(slopes) - 1, 1)
    for s, p in zip(slopes, (p for _, p in columns)):
        for iv in p.intervals:
            ax.add_patch(Rectangle((s - step / 2, float(iv.lo)), step, float(iv.hi - iv.lo),
                                   color=COLOURS[iv.outcome.value], linewidth=0))
    ax.set_xlim(slopes[0] - step / 2, slopes[-1] + step / 2)
    ax.set_ylim(0, 1)
    ax.set_xlabel("slope s = tan(alpha)")
    ax.set_ylabel("entry height y0")
    ax.set_title(title)
    ax.legend(handles=[Patch(color=c, label=o) for o, c in COLOURS.items()
                       if o in {"exit", "returned", "corner", "undecided"}],
              loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
