"""ldw_report.png: offset, DLC and rate of departure against time, with the warnings shaded.

Three panels over the whole run (segments one after the other, their boundaries marked): the
lateral offset, the DLC of both sides with the ISO 17361 latest warning line, and the rate of
departure towards the left marking; estimates as solid lines, ground truth (synthetic runs)
dashed; the time each side warns is shaded (left red, right blue), and a strip at the foot of
the first panel marks the turn signal (green) and standby below the speed gate (grey). The
legends stand right of the panels, outside the data.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ldw_demo.records import FrameRecord  # noqa: E402
from ldw_demo.rules import LATEST_WARNING_LINE_M  # noqa: E402
from pyroneld import atomic  # noqa: E402

FIGSIZE_IN = (15.0, 9.0)  # the legends take the right 2 inches
DPI = 110
SHADE_ALPHA = 0.25
STRIP_HEIGHT = 0.06  # share of the panel height
SIDE_COLOURS = {"left": "tab:red", "right": "tab:blue"}


def _series(records: Sequence[FrameRecord], name: str) -> np.ndarray:
    return np.array([np.nan if getattr(r, name) is None else getattr(r, name) for r in records])


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, end) index pairs of the True runs of ``mask`` (end exclusive)."""
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True))


def plot_report(
    records: Sequence[FrameRecord], segment_names: Sequence[str], path: str | Path
) -> Path:
    """Draw the report of a run into ``path`` (PNG)."""
    t = _series(records, "t_drive")
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=FIGSIZE_IN)
    ax_off, ax_dlc, ax_rate = axes
    ax_off.plot(t, _series(records, "offset"), color="k", lw=1.2, label="estimate")
    ax_off.plot(
        t, _series(records, "truth_offset"), color="tab:orange", ls="--", lw=1.0, label="truth"
    )
    ax_off.set_ylabel("lateral offset (m, left +)")
    for side in ("left", "right"):
        c = SIDE_COLOURS[side]
        ax_dlc.plot(t, _series(records, f"dlc_{side}"), color=c, lw=1.2, label=f"DLC {side}")
        ax_dlc.plot(
            t,
            _series(records, f"truth_dlc_{side}"),
            color=c,
            ls="--",
            lw=0.9,
            label=f"true DLC {side}",
        )
    ax_dlc.axhline(0.0, color="k", lw=0.6)
    ax_dlc.axhline(
        LATEST_WARNING_LINE_M, color="k", ls=":", lw=0.8, label="ISO 17361 latest warning line"
    )
    ax_dlc.set_ylabel("DLC (m, inside +)")
    ax_rate.plot(t, _series(records, "rate_left"), color="k", lw=1.2, label="estimate")
    ax_rate.plot(
        t, _series(records, "truth_rate_left"), color="tab:orange", ls="--", lw=1.0, label="truth"
    )
    ax_rate.set_ylabel("rate towards left (m/s)")
    ax_rate.set_xlabel("drive time (s)")
    for side in ("left", "right"):
        mask = np.array([getattr(r, f"warning_{side}") for r in records], dtype=bool)
        for k, (i0, i1) in enumerate(_runs(mask)):
            for ax in axes:
                label = f"warning {side}" if (k == 0 and ax is ax_off) else None
                ax.axvspan(
                    t[i0], t[i1 - 1], color=SIDE_COLOURS[side], alpha=SHADE_ALPHA, label=label
                )
    signal = np.array([r.turn_signal != "off" for r in records], dtype=bool)
    standby = np.array([r.state == "STANDBY" for r in records], dtype=bool)
    strips = ((signal, "tab:green", "turn signal on"), (standby, "0.6", "standby"))
    for mask, colour, name in strips:
        for k, (i0, i1) in enumerate(_runs(mask)):
            label = name if k == 0 else None
            ax_off.axvspan(t[i0], t[i1 - 1], ymax=STRIP_HEIGHT, color=colour, label=label)
    seg = np.array([r.segment for r in records])
    for k, name in enumerate(segment_names):
        idx = np.flatnonzero(seg == k)
        if idx.size == 0:
            continue
        for ax in axes:
            ax.axvline(t[idx[0]], color="grey", lw=0.6)
        ax_off.text(
            t[idx[0]],
            1.02,
            name,
            transform=ax_off.get_xaxis_transform(),
            fontsize=7,
            rotation=20,
            ha="left",
            va="bottom",
        )
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, borderaxespad=0.0)
    fig.tight_layout()
    out = Path(path)
    try:
        with atomic.atomic_path(out) as temp:  # a failed save leaves no half PNG
            fig.savefig(temp, dpi=DPI, format="png")
    finally:
        plt.close(fig)
    return out
