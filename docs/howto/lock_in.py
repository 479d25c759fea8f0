"""Draw the lock-in figure of docs/howto/train-your-own-env.md, from the page's own example.

``python docs/howto/lock_in.py`` runs the page's first Python block (the
``WindyBridge`` environment), trains Improved PARP with the seeds the page
uses (0: it learns the bridge; 3: one gust on the first crossing locks the
way out) and writes ``docs/howto/lock-in.png``: each cell of the bridge
with its two rules, drawn by networkx over matplotlib, coloured by what
the learner makes of them.

``python docs/howto/lock_in.py --measure`` prints instead how many of 30
seeds lock in under each remedy the page discusses (the page quotes them).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import gymnasium as gym
import matplotlib

matplotlib.use("Agg")
import networkx as nx  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import xol  # noqa: E402
from xol.sim.gym import make_agent, sparse, train  # noqa: E402

HERE = Path(__file__).resolve().parent
PAGE = HERE / "train-your-own-env.md"
OUT = HERE / "lock-in.png"
BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def page_blocks() -> list[str]:
    """The page's Python code blocks, in order."""
    return BLOCK.findall(PAGE.read_text(encoding="utf-8"))


def bridge_class():
    ns: dict = {}
    exec(compile(page_blocks()[0], str(PAGE), "exec"), ns)
    return ns["WindyBridge"]


def trained(seed: int, learner=xol.ImprovedPARP, episodes: int = 300, **kw):
    env = gym.wrappers.TimeLimit(bridge_class()(), max_episode_steps=60)
    agent = make_agent(env, learner, seed=seed)
    log = train(agent, env, episodes, seed=seed, progress=False, **kw)
    return agent, log


def draw(ax, agent, title: str) -> None:
    cells = agent.index.capacity
    g = nx.MultiDiGraph()
    pos = {c: (c, 0.0) for c in range(cells)}
    pos["river"] = (3.0, -1.3)
    g.add_nodes_from(pos)
    edges = []  # (u, v, action, colour, width, style, label)
    for c in range(cells - 1):  # the goal has no rules
        p = agent.policy(c)
        for a, target in ((1, c + 1), (0, max(c - 1, 0))):
            n = int(agent.n[c, a])
            pl = agent.penalty_level(c, a)
            if n == 0:
                colour = "#bbbbbb"
            elif pl > agent.gamma:
                colour = "#d62728"  # a penalty rule: PL > gamma
            elif agent.cls[c, a] == 2:
                colour = "#2ca02c"  # rational, no penalty rule: a candidate
            else:
                colour = "#1f77b4"
            edges.append((c, target, a, colour, 0.8 + 4.0 * p[a], "solid" if n else "dotted", f"N={n}\nPL={pl:.2f}"))
    g.add_edges_from((u, v, a) for u, v, a, *_ in edges)
    nx.draw_networkx_nodes(
        g, pos, ax=ax, nodelist=list(range(cells)), node_color="#f2f2f2", edgecolors="#444444", node_size=650
    )
    nx.draw_networkx_nodes(
        g, pos, ax=ax, nodelist=["river"], node_color="#cfe3f7", edgecolors="#444444", node_size=1100, node_shape="s"
    )
    nx.draw_networkx_labels(g, pos, ax=ax, labels={**{c: str(c) for c in range(cells)}, "river": "river"}, font_size=9)
    for u, v, a, colour, width, style, label in edges:
        # arc3 bends to the same side for both directions with the same sign:
        # forward (left to right) arcs go above, back arcs below.
        nx.draw_networkx_edges(
            g,
            pos,
            ax=ax,
            edgelist=[(u, v)],
            edge_color=colour,
            width=width,
            style=style,
            connectionstyle="arc3,rad=-0.45",
            arrows=True,
            arrowsize=12,
            node_size=700,
        )
        x = (pos[u][0] + pos[v][0]) / 2 if u != v else pos[u][0] - 0.45
        ax.text(x, 0.42 if a == 1 else -0.45, label, ha="center", va="center", fontsize=6.5, color="#333333")
    ax.annotate(
        "",
        xy=(3.0, -1.05),
        xytext=(3.0, -0.2),
        arrowprops={"arrowstyle": "-|>", "color": "#d62728", "linestyle": "dashed", "lw": 1.0},
    )
    ax.text(3.08, -0.8, "gust (p = 0.1)\non forward", fontsize=6.5, color="#d62728", ha="left")
    ax.set_title(title, fontsize=10)
    ax.set_xlim(-0.9, cells - 0.2)
    ax.set_ylim(-1.8, 0.9)
    ax.axis("off")


def figure() -> Figure:
    fig = Figure(figsize=(9, 5.6), layout="constrained")
    top, bottom = fig.subplots(2, 1)
    good, log_good = trained(0)
    bad, log_bad = trained(3)
    draw(top, good, f"seed 0: learned (success {log_good.success_rate(last=100):.2f} in the last 100)")
    draw(
        bottom, bad, f"seed 3: a gust on the first crossing; locked out (success {log_bad.success_rate(last=100):.2f})"
    )
    fig.text(
        0.01,
        0.005,
        "forward rules above, back rules below; width = probability in policy(); "
        "red: penalty rule (PL > γ = 0.8), green: rational candidate, blue: other tried rule, grey dotted: untried",
        fontsize=7,
    )
    return fig


def measure(seeds: int = 30) -> None:
    ns: dict = {"xol": xol}
    curious = next(b for b in page_blocks() if "class Curious" in b)
    exec(compile(curious.split("\n\n\ncurious =")[0], str(PAGE), "exec"), ns)  # the class only

    def river_none(reward, terminated, truncated, info):
        return "reward" if terminated and reward > 0 else None

    variants = [
        ("Improved PARP, gamma 0.8", xol.ImprovedPARP, {}),
        ("gamma 1.0", None, {"gamma": 1.0}),
        ("timeouts as penalties", xol.ImprovedPARP, {"outcome": sparse("penalty")}),
        ("Curious, epsilon 0.1", ns["Curious"], {}),
        ("the river as no outcome", xol.ImprovedPARP, {"outcome": river_none}),
    ]
    for name, learner, kw in variants:
        rates = []
        for seed in range(seeds):
            env = gym.wrappers.TimeLimit(bridge_class()(), max_episode_steps=60)
            if learner is None:
                agent = make_agent(env, xol.ImprovedPARP, seed=seed, **kw)
                log = train(agent, env, 300, seed=seed, progress=False)
            else:
                log = train(make_agent(env, learner, seed=seed), env, 300, seed=seed, progress=False, **kw)
            rates.append(log.success_rate(last=100))
        print(
            f"{name:28s} locked in (last-100 success < 0.5): {sum(r < 0.5 for r in rates):2d}/{seeds}, "
            f"mean last-100 success {np.mean(rates):.3f}"
        )


if __name__ == "__main__":
    if "--measure" in sys.argv:
        measure()
    else:
        figure().savefig(OUT, dpi=110)
        print(f"wrote {OUT.name}")
