"""The pictures of the docs, drawn by code when the site is built.

Each function draws one figure with matplotlib (and networkx for graphs)
from xol itself — the episodes through :func:`xol.detours`, the judgment
through :func:`xol.prj`, the field from :class:`xol.sim.soccer.SoccerConfig`,
the γ sweep from a committed reproduction run — so a picture cannot drift
from the code.  :func:`draw_all` writes them as PNG files into
``docs/_generated/`` (not committed) at the start of every build; pages show
them with MyST's ``{figure}``, each with alt text.

Fonts are sized for reading at the column width of the theme (about
700 px): 11 pt text in figures drawn 7 inches wide at 110 dpi.
"""

from __future__ import annotations

import math
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1]
ROOT = DOCS.parent
OUT = DOCS / "_generated"

#: Colours used across the figures (colour-blind safe: Okabe–Ito).
BLUE, ORANGE, GREEN, RED, GREY, PURPLE = "#0072B2", "#E69F00", "#009E73", "#D55E00", "#777777", "#CC79A7"


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update(
        {
            "font.size": 11,
            "axes.titlesize": 12,
            "axes.labelsize": 11,
            "legend.fontsize": 10,
            "figure.dpi": 110,
            "savefig.dpi": 110,
        }
    )
    return plt


def _draw_edges(ax, pos, edges, colour=lambda e: GREY, style=lambda e: "solid", node_gap=0.16):
    """Arrows ``u -> v`` with their labels; a pair of opposite arrows is drawn as two arcs, a loop as a loop.

    ``edges`` maps ``(u, v)`` to a label.  Labels sit beside the middle of
    their arrow, so the two labels of a pair never overlap.
    """
    from matplotlib.patches import FancyArrowPatch

    for (u, v), label in edges.items():
        (x1, y1), (x2, y2) = pos[u], pos[v]
        if u == v:  # a loop above the node
            arrow = FancyArrowPatch(
                (x1 - 0.08, y1 + node_gap),
                (x1 + 0.08, y1 + node_gap),
                connectionstyle="arc3,rad=-2.2",
                arrowstyle="-|>",
                mutation_scale=16,
                color=colour((u, v)),
                linestyle=style((u, v)),
                linewidth=1.8,
            )
            ax.add_patch(arrow)
            ax.text(x1, y1 + node_gap + 0.32, label, ha="center", fontsize=11)
            continue
        rad = 0.25 if (v, u) in edges else 0.0
        dx, dy = x2 - x1, y2 - y1
        d = math.hypot(dx, dy)
        ux, uy = dx / d, dy / d
        start, end = (x1 + node_gap * ux, y1 + node_gap * uy), (x2 - node_gap * ux, y2 - node_gap * uy)
        ax.add_patch(
            FancyArrowPatch(
                start,
                end,
                connectionstyle=f"arc3,rad={rad}",
                arrowstyle="-|>",
                mutation_scale=16,
                color=colour((u, v)),
                linestyle=style((u, v)),
                linewidth=1.8,
            )
        )
        # label at the arc's middle, pushed to the side the arc bends to (or above a straight arrow)
        nx_, ny_ = uy, -ux  # the right-hand normal of u -> v
        off = (rad * d / 2 if rad else 0.0) + 0.09
        mx, my = (x1 + x2) / 2 + nx_ * off, (y1 + y2) / 2 + ny_ * off
        ax.text(
            mx,
            my,
            label,
            ha="center",
            va="center",
            fontsize=11,
            bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "none"},
        )


#: The selections of the paper's Fig. 1 b): two episodes, each ended by a reward.
FIG1_EPISODES = [
    [("x", "b"), ("x", "a"), ("y", "a"), ("z", "a"), ("y", "b")],
    [("x", "a"), ("z", "a"), ("y", "b")],
]


def fig1_world(path: Path) -> None:
    """The transitions of Fig. 1's two episodes as a graph: states, rules as labelled arrows, the reward."""
    from matplotlib.patches import Circle, FancyBboxPatch

    plt = _plt()
    edges: dict[tuple[str, str], set[str]] = {}
    for episode in FIG1_EPISODES:
        for (s, a), (s2, _) in zip(episode, episode[1:]):
            edges.setdefault((s, s2), set()).add(f"{s}{a}")
        s, a = episode[-1]
        edges.setdefault((s, "reward"), set()).add(f"{s}{a}")
    pos = {"x": (0.0, 0.0), "y": (1.6, 0.55), "z": (1.6, -0.75), "reward": (3.2, 0.55)}
    fig, ax = plt.subplots(figsize=(7, 3.4))
    _draw_edges(ax, pos, {k: ", ".join(sorted(v)) for k, v in edges.items()}, node_gap=0.17)
    for s in ("x", "y", "z"):
        ax.add_patch(Circle(pos[s], 0.15, facecolor="white", edgecolor=BLUE, linewidth=2, zorder=3))
        ax.text(*pos[s], s, ha="center", va="center", fontsize=14, zorder=4)
    rx, ry = pos["reward"]
    ax.add_patch(
        FancyBboxPatch(
            (rx - 0.3, ry - 0.14),
            0.6,
            0.28,
            boxstyle="round,pad=0.02",
            facecolor="#fff4d6",
            edgecolor=ORANGE,
            linewidth=2,
            zorder=3,
        )
    )
    ax.text(rx, ry, "reward", ha="center", va="center", fontsize=12, zorder=4)
    ax.set_xlim(-0.5, 3.7)
    ax.set_ylim(-1.05, 1.0)
    ax.set_aspect("equal")
    ax.set_title("Fig. 1 a): what the two episodes selected (xa led to y once and to z once)")
    ax.set_axis_off()
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def fig1_episodes(path: Path) -> None:
    """Fig. 1 b): each episode as a strip of rules, its detours shaded and its rational rules marked."""
    import xol

    plt = _plt()
    fig, axes = plt.subplots(len(FIG1_EPISODES), 1, figsize=(7, 2.6))
    for k, (ax, episode) in enumerate(zip(axes, FIG1_EPISODES)):
        rational = xol.rational_rules(episode)
        for i, j in xol.detours(episode):
            ax.add_patch(plt.Rectangle((i - 0.45, -0.42), j - i + 0.9 - 1, 0.84, color="#f2d0c4", zorder=0))
        for i, (s, a) in enumerate(episode):
            good = (s, a) in rational
            ax.add_patch(
                plt.Rectangle(
                    (i - 0.38, -0.3),
                    0.76,
                    0.6,
                    fill=True,
                    zorder=1,
                    facecolor="#d7ecf7" if good else "white",
                    edgecolor=BLUE if good else GREY,
                    linewidth=2 if good else 1,
                )
            )
            ax.text(i, 0, f"{s}{a}", ha="center", va="center", fontsize=13, zorder=2)
        ax.text(len(episode) - 0.35, 0, "→ reward", va="center", fontsize=11, color=ORANGE)
        ax.text(-0.9, 0, f"episode {k + 1}", ha="right", va="center", fontsize=11)
        ax.set_xlim(-2.6, 6.6)
        ax.set_ylim(-0.6, 0.6)
        ax.set_axis_off()
    axes[0].set_title("Fig. 1 b): detours shaded; rational rules in blue boxes (xol.detours, xol.rational_rules)")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


#: The transitions of the PRJ worked example (spec/core.md §6; docs/explanation/prj-fixpoint.md).
PRJ_T = {("x", "a"): {"y"}, ("x", "b"): {"w"}, ("y", "a"): {"z"}, ("z", "a"): set()}


def prj_example(path: Path) -> None:
    """The PRJ worked example, judged twice: za penalised; and za penalised with xb irrational."""
    from matplotlib.patches import Circle

    import xol

    plt = _plt()
    cases = [("za penalised", frozenset()), ("za penalised, xb irrational", frozenset({("x", "b")}))]
    fig, axes = plt.subplots(1, 2, figsize=(7.6, 3.1))
    pos = {"w": (0.0, 0.8), "x": (1.0, 0.0), "y": (2.0, 0.8), "z": (3.0, 0.0)}
    edges = {(s, s2): f"{s}{a}" for (s, a), succ in PRJ_T.items() for s2 in succ}
    rule_of = {(s, s2): (s, a) for (s, a), succ in PRJ_T.items() for s2 in succ}
    for ax, (title, irrational) in zip(axes, cases):
        judged = xol.prj(PRJ_T, penalized={("z", "a")}, irrational=irrational)
        _draw_edges(
            ax,
            pos,
            edges,
            node_gap=0.2,
            colour=lambda e, judged=judged: RED if rule_of[e] in judged.rules else GREY,
            style=lambda e, irrational=irrational: "dotted" if rule_of[e] in irrational else "solid",
        )
        for s, (x, y) in pos.items():
            marked = s in judged.states
            ax.add_patch(
                Circle(
                    (x, y),
                    0.19,
                    facecolor=RED if marked else "white",
                    edgecolor=RED if marked else BLUE,
                    linewidth=2,
                    zorder=3,
                )
            )
            ax.text(x, y, s, ha="center", va="center", fontsize=13, color="white" if marked else "black", zorder=4)
        zx, zy = pos["z"]
        ax.annotate(
            "za: penalty",
            xy=(zx, zy - 0.2),
            xytext=(zx - 0.2, zy - 0.75),
            ha="center",
            color=RED,
            fontsize=10,
            arrowprops={"arrowstyle": "->", "color": RED},
        )
        ax.set_title(title, fontsize=11)
        ax.set_xlim(-0.4, 3.4)
        ax.set_ylim(-0.95, 1.2)
        ax.set_aspect("equal")
        ax.set_axis_off()
    fig.suptitle("PRJ's worked example: penalty rules and states in red; dotted = irrational", fontsize=11)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def soccer_field(path: Path) -> None:
    """The field at the start of a trial, with the passer's ball and mate bins and the 40 cm rule."""
    from matplotlib.patches import Circle, Rectangle, Wedge

    from xol.sim.soccer import SoccerConfig

    plt = _plt()
    c = SoccerConfig()
    fig, ax = plt.subplots(figsize=(7, 5.0))
    L, W = c.field_length, c.field_width
    ax.add_patch(Rectangle((-L / 2, -W / 2), L, W, facecolor="#e8f3e8", edgecolor="#2f6f2f", linewidth=2))
    x0, y0, th0 = c.learner_0_start
    # The passer's ball bins: quadrants around its heading, near and far rings (SOC-10).
    for q, name in enumerate(("front", "left", "back", "right")):
        start = math.degrees(th0) - 45 + 90 * q
        ax.add_patch(
            Wedge(
                (x0, y0),
                c.near_distance,
                start,
                start + 90,
                facecolor="none",
                edgecolor=BLUE,
                linewidth=1,
                linestyle="--",
            )
        )
        mid = math.radians(start + 45)
        ax.text(
            x0 + 0.72 * c.near_distance * math.cos(mid),
            y0 + 0.72 * c.near_distance * math.sin(mid),
            name,
            ha="center",
            va="center",
            fontsize=9,
            color=BLUE,
        )
    ax.add_patch(Circle((x0, y0), c.min_pass_distance, facecolor="none", edgecolor=PURPLE, linewidth=2))
    ax.annotate(
        f"{c.min_pass_distance * 100:.0f} cm: a pass shorter than this is a penalty\n"
        "(short pass), and a mate this close is bin 0",
        xy=(x0, y0 - c.min_pass_distance),
        xytext=(x0 - 0.55, -W / 2 + 0.08),
        fontsize=9,
        color=PURPLE,
        arrowprops={"arrowstyle": "->", "color": PURPLE},
    )
    ax.text(
        x0 - c.near_distance,
        y0 + c.near_distance + 0.04,
        f"near ring: {c.near_distance * 100:.0f} cm",
        fontsize=9,
        color=BLUE,
    )
    robots = [
        (c.learner_0_start, BLUE, "learner_0 (passer)"),
        (c.learner_1_start, GREEN, "learner_1 (receiver)"),
        (c.opponent_start, RED, "opponent"),
    ]
    for (x, y, th), colour, label in robots:
        ax.add_patch(Circle((x, y), c.robot_radius, facecolor=colour, edgecolor="black", zorder=3))
        ax.plot(
            [x, x + 1.6 * c.robot_radius * math.cos(th)],
            [y, y + 1.6 * c.robot_radius * math.sin(th)],
            color="black",
            linewidth=2,
            zorder=4,
        )
        ax.text(x, y + c.robot_radius + 0.06, label, ha="center", fontsize=10, zorder=5)
    bx, by = c.ball_start
    ax.add_patch(Circle((bx, by), max(c.ball_radius, 0.025), facecolor=ORANGE, edgecolor="black", zorder=4))
    ax.annotate(
        "ball",
        xy=(bx, by),
        xytext=(bx + 0.15, by - 0.3),
        fontsize=10,
        arrowprops={"arrowstyle": "->", "color": "black"},
    )
    ax.annotate(
        "",
        xy=c.learner_1_start[:2],
        xytext=(bx, by),
        arrowprops={"arrowstyle": "->", "color": GREEN, "linestyle": ":", "linewidth": 1.5},
    )
    ax.text(0.05, -0.22, "the pass", color=GREEN, fontsize=10)
    ax.set_xlim(-L / 2 - 0.1, L / 2 + 0.1)
    ax.set_ylim(-W / 2 - 0.1, W / 2 + 0.1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"The field, {L:g} m × {W:g} m, at the start of a trial (SoccerConfig defaults)")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def gamma_sweep(path: Path) -> bool:
    """Late success of Improved PARP against γ in the largest committed run, with PAPS for reference."""
    import csv

    from xol_results import runs

    best = next(
        (r for r in runs() if len(r.experiment.get("gammas", [])) > 2 and (r.path / "summary.csv").exists()), None
    )
    if best is None:
        return False
    every = list(csv.DictReader((best.path / "summary.csv").open(encoding="utf-8")))
    if not every:
        return False
    last: dict[tuple[str, str], dict] = {}
    for row in every:  # one row per arm and block: keep each arm's last block
        key = (row.get("method", ""), row.get("gamma", ""))
        if key not in last or int(row["block"]) > int(last[key]["block"]):
            last[key] = row
    rows = list(last.values())
    cols = rows[0].keys()
    col, err = "success_mean", "success_se"
    if col not in cols or err not in cols:
        return False
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3.6))
    gam, mean, se = [], [], []
    for row in rows:
        if row.get("method") == "improved_parp" and row.get("gamma") not in (None, ""):
            gam.append(float(row["gamma"]))
            mean.append(float(row[col]))
            se.append(float(row[err]) if err and row.get(err) not in (None, "") else 0.0)
    order = sorted(range(len(gam)), key=gam.__getitem__)
    gam, mean, se = [gam[i] for i in order], [mean[i] for i in order], [se[i] for i in order]
    ax.errorbar(gam, mean, yerr=se, marker="o", color=BLUE, capsize=4, label="Improved PARP")
    for row in rows:
        if row.get("method") in ("paps", "q_learning", "random"):
            ax.axhline(
                float(row[col]),
                linestyle="--",
                linewidth=1,
                color={"paps": ORANGE, "q_learning": GREEN, "random": GREY}[row["method"]],
                label={"paps": "PAPS", "q_learning": "Q-learning", "random": "random"}[row["method"]],
            )
    ax.axvline(0.8, color=PURPLE, linewidth=1, linestyle=":")
    ax.text(0.805, ax.get_ylim()[1] - 8, "paper's γ = 0.8", color=PURPLE, fontsize=9)
    ax.set_xlabel("γ")
    trials = max(int(r["trials"]) for r in rows)
    ax.set_ylabel(f"success (%) in trials {trials - best.experiment['job'].get('block', 100) + 1}–{trials}")
    ax.set_title(f"The γ sweep of run {best.slug} (last block; mean ± 1 s.e. across seeds)", fontsize=11)
    ax.legend(loc="best")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True


#: file name -> drawing function
FIGURES = {
    "fig1-world.png": fig1_world,
    "fig1-episodes.png": fig1_episodes,
    "prj-example.png": prj_example,
    "soccer-field.png": soccer_field,
    "gamma-sweep.png": gamma_sweep,
}


def draw_all(app=None) -> list[Path]:
    """Draw every figure into ``docs/_generated/``; return the paths written."""
    OUT.mkdir(parents=True, exist_ok=True)
    written = []
    for name, draw in FIGURES.items():
        path = OUT / name
        if draw(path) is not False:
            written.append(path)
    return written
