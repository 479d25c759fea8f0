"""Figures in the style of the paper's Figs. 6-9 and 16: rate against trials, mean with a band across seeds (REP-17).

Matplotlib with the Agg backend, imported only here.  Each figure's
caption, drawn under the axes, says what the band is and lists every
departure from the paper's settings (REP-8).
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np

from .analysis import LEARNED, Rates, seed_spread
from .experiment import departures, method_label

__all__ = ["write_figures", "FIGURES", "BAND", "SEEDS_FIGURE"]

#: The per-seed distribution of late success (REP-17a).
SEEDS_FIGURE = "late_success_by_seed.png"

#: What the shaded band is.
BAND = "the band is ±1 standard error of the mean across seeds"

#: file name -> (title, rate, which arms)
FIGURES = {
    "fig6_paps_success.png": ("Success rate (%) of pass behaviour by PAPS", "success", "paps"),
    "fig7_improved_parp_success.png": ("Success rate (%) of pass behaviour by Improved PARP", "success", "iparp"),
    "fig8_improved_parp_timeout.png": ("TimeOut rate (%) by Improved PARP", "timeout", "iparp"),
    "fig9_improved_parp_miss.png": ("Miss rate (%) of pass behaviour by Improved PARP", "miss", "iparp"),
    "fig16_success_iparp_q_random.png": (
        "Success rate (%): Improved PARP γ=0.8, Q-learning and random",
        "success",
        "fig16",
    ),
    "all_methods_success.png": ("Success rate (%) of every method", "success", "all"),
}


def _arms(rates: Rates, which: str) -> list:
    arms = list(rates.values)
    if which == "paps":
        return [a for a in arms if a[0] == "paps"]
    if which == "iparp":
        return [a for a in arms if a[0] == "improved_parp"]
    if which == "fig16":
        return [a for a in arms if a in (("improved_parp", 0.8), ("q_learning", None), ("random", None))]
    return arms


def _initial_point(rates: Rates, rate: str):
    """The random walk's first block, plotted at trial 0 (paper §4.2, RI-3); None without a random arm."""
    rnd = rates.arm("random")
    if rnd is None:
        return None
    v = rnd[rate][:, 0]
    v = v[~np.isnan(v)]
    return float(v.mean()) if len(v) else None


def caption(rates: Rates) -> str:
    """The caption of every figure: seeds, band, departures."""
    exp = rates.exp
    deps = departures(exp)
    done = len({job.seed for job in rates.results})
    seeds = f"{done} seeds" if done == len(exp.seeds) else f"the {done} of {len(exp.seeds)} seeds finished"
    text = (
        f"Mean over {seeds} per line; {BAND}. One point per {exp.job.block} trials; "
        "the point at 0 trials is the random walk's first block. "
    )
    text += "Departures from the paper: " + "; ".join(deps) + "." if deps else "The paper's settings."
    return text


def write_figures(rates: Rates, folder: Path | str) -> list[Path]:
    """Write the figures of :data:`FIGURES` that have data into ``folder``; return their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    # The caption is read at the docs' column width (about 700 px for the
    # 825 px figure): 9 pt, wrapped at 105 characters, stays legible there.
    cap = "\n".join(textwrap.wrap(caption(rates).replace("`", ""), 105))
    n_cap = cap.count("\n") + 1
    written = []
    x = rates.x()
    for name, (title, rate, which) in FIGURES.items():
        arms = _arms(rates, which)
        if not arms:
            continue
        cap_h = 0.17 * n_cap + 0.1  # inches of caption under the axes
        fig_h = 4.2 + cap_h
        fig, ax = plt.subplots(figsize=(7.5, fig_h))
        start = _initial_point(rates, rate)
        cmap = plt.get_cmap("viridis" if which == "iparp" else "tab10")
        for i, arm in enumerate(arms):
            a = rates.values[arm][rate]
            n = np.sum(~np.isnan(a), axis=0)
            if not n.any():
                continue
            cols = range(a.shape[1])
            mean = np.array([np.nanmean(a[:, b]) if n[b] else np.nan for b in cols])
            se = np.array([np.nanstd(a[:, b], ddof=1) / math.sqrt(n[b]) if n[b] > 1 else 0.0 for b in cols])
            xs, ys = x, mean
            if start is not None:
                xs, ys = np.concatenate([[0], x]), np.concatenate([[start], mean])
            colour = cmap(i / max(1, len(arms) - 1)) if which == "iparp" else cmap(i % 10)
            ax.plot(xs, ys, marker="o", ms=3, color=colour, label=method_label(*arm))
            ax.fill_between(x, mean - se, mean + se, color=colour, alpha=0.2, linewidth=0)
            if which == "fig16" and arm[0] == "improved_parp" and len(a) <= 10:
                # Fig. 16 shows Improved PARP's seeds one by one (SEED_1 ... SEED_4).
                for k, row in enumerate(a):
                    ax.plot(
                        x,
                        row,
                        color=colour,
                        lw=0.9,
                        alpha=0.7,
                        ls=":",
                        label=f"{method_label(*arm)}, single seeds" if k == 0 else None,
                    )
        ax.set_xlabel("trials")
        ax.set_ylabel(f"{rate.replace('_', ' ')} rate (%)")
        ax.set_ylim(-2, 102)
        ax.set_xlim(0, x[-1])
        ax.set_title(title)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=9, loc="best")
        written.append(_save(fig, plt, folder, name, cap, (cap_h + 0.55) / fig_h, 1 - 0.35 / fig_h))
    seeds = _write_seed_strip(rates, folder, plt)
    if seeds is not None:
        written.append(seeds)
    return written


def _write_seed_strip(rates: Rates, folder: Path, plt) -> Path | None:
    """One dot per seed of each arm's late success, with its mean and median (REP-17a)."""
    arms = [a for a in rates.values if seed_spread(rates, a).n]
    if not arms:
        return None
    exp = rates.exp
    k = max(1, math.ceil(exp.job.blocks / 4))
    cap = (
        f"Each dot is one seed's late success: its mean over the last {k} of {exp.job.blocks} blocks "
        f"({k * exp.job.block} trials). Bar: mean; diamond: median. Dots are spread sideways by seed only "
        f"to keep them apart. Above the dashed line at {LEARNED:g} % a seed counts as learned, below "
        f"{100 - LEARNED:g} % as stuck; above each column: seeds learned (↑) and stuck (↓) of those finished."
    )
    cap = "\n".join(textwrap.wrap(cap, 105))
    cap_h = 0.17 * (cap.count("\n") + 1) + 0.1
    fig_h = 4.6 + cap_h
    fig, ax = plt.subplots(figsize=(7.5, fig_h))
    golden = (math.sqrt(5) - 1) / 2
    for i, arm in enumerate(arms):
        sp = seed_spread(rates, arm)
        offsets = np.array([((j * golden) % 1.0 - 0.5) * 0.6 for j in range(sp.n)])
        ys = np.array([v for _, v in sp.values])
        colour = plt.get_cmap("tab10")(i % 10)
        ax.scatter(i + offsets, ys, s=14, color=colour, alpha=0.7, linewidths=0)
        ax.hlines(sp.mean, i - 0.38, i + 0.38, color="black", lw=1.6)
        ax.plot([i], [sp.median], marker="D", color="black", ms=5, mfc="white")
        ax.text(i, 104, f"{sp.learned}/{sp.n} ↑\n{sp.stuck}/{sp.n} ↓", ha="center", va="bottom", fontsize=7)
    ax.axhline(LEARNED, color="grey", ls="--", lw=0.8)
    ax.axhline(100 - LEARNED, color="grey", ls="--", lw=0.8)
    ax.set_xticks(range(len(arms)), [method_label(*a) for a in arms], rotation=30, ha="right", fontsize=8)
    ax.set_ylim(-2, 116)
    ax.set_yticks(range(0, 101, 20))
    ax.set_ylabel("late success rate (%)")
    ax.set_title("Late success per seed", pad=4)
    ax.grid(alpha=0.3, axis="y")
    return _save(fig, plt, folder, SEEDS_FIGURE, cap, (cap_h + 1.2) / fig_h, 1 - 0.35 / fig_h)


def _save(fig, plt, folder: Path, name: str, cap: str, bottom: float, top: float, left: float = 0.09) -> Path:
    """Lay out, caption and write a figure, atomically (a half-written file is never left under its name)."""
    fig.subplots_adjust(bottom=bottom, top=top, left=left, right=0.98)
    fig.text(0.01, 0.01, cap, fontsize=9, va="bottom", ha="left", family="sans-serif")
    path = folder / name
    tmp = folder / f".tmp-{name}"
    fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    tmp.replace(path)
    return path
