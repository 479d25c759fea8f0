"""``xol compare --quick`` runs in seconds and writes every output, with figures and report (issue 3 item 4,
issue 11 item 4)."""

import csv
import json
import re

import numpy as np
import pytest
from scipy import stats

import xol
from xol import cli
from xol.sim import compare
from xol.sim.compare import fit_exponent, fixed_overhead, traced_bytes, trials_to_90

OUTPUTS = (
    "learning.csv",
    "curves.csv",
    "summary.csv",
    "memory.csv",
    "ps_minus.csv",
    "fits.json",
    "learning.png",
    "memory.png",
    "report.md",
)
LABELS = {"PARP", "Improved PARP γ=0", "Improved PARP γ=0.8", "PAPS", "Q-learning", "random"}


def _csv(path):
    return list(csv.DictReader(path.open(encoding="utf-8")))


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("compare")
    assert cli.main(["compare", "--quick", "--jobs", "1", "--out", str(out)]) == 0
    return out


@pytest.mark.spec("WLD-9", "WLD-13", "AG-6")
def test_quick_compare_writes_every_output(quick):
    for name in OUTPUTS:
        assert (quick / name).stat().st_size > 0, name
    for name in ("learning.png", "memory.png"):
        assert (quick / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = _csv(quick / "learning.csv")
    assert {r["agent"] for r in rows} == LABELS  # Improved PARP at γ = 0 and at the library default
    assert {r["family"] for r in rows} == {"MDP", "POMDP"}
    assert {int(r["n_states"]) for r in rows} == set(compare.PRESETS["quick"]["sizes"])
    for r in rows:
        assert 0 <= float(r["success_rate"]) <= 1 and 0 <= float(r["penalty_rate"]) <= 1
        assert float(r["bytes"]) > 0 and float(r["traced_bytes"]) > 0
    ps = {r["agent"]: r for r in _csv(quick / "ps_minus.csv") if r["seed"] == "0"}
    # §2.2: PAPS ends on the rule with the 90 % risk, Improved PARP on the 10 % one
    assert float(ps["PAPS"]["penalty_rate"]) > 0.5 > 0.3 > float(ps["Improved PARP γ=0.8"]["penalty_rate"])


def test_the_curve_is_the_success_rate_of_each_twentieth(quick):
    curves = _csv(quick / "curves.csv")
    trials = compare.PRESETS["quick"]["trials"]
    block = trials // compare.CURVE_POINTS
    one = [r for r in curves if (r["family"], r["n_states"], r["seed"], r["agent"]) == ("MDP", "10", "0", "PARP")]
    assert [int(r["trial"]) for r in one] == list(range(block, trials + 1, block))
    for r in one:
        assert float(r["success_rate"]) * block == pytest.approx(round(float(r["success_rate"]) * block))
    # the last fifth of the curve is the summary's success rate
    row = next(
        r
        for r in _csv(quick / "learning.csv")
        if (r["family"], r["n_states"], r["seed"], r["agent"]) == ("MDP", "10", "0", "PARP")
    )
    tail = one[-compare.CURVE_POINTS // 5 :]
    assert np.mean([float(r["success_rate"]) for r in tail]) == pytest.approx(float(row["success_rate"]))


def test_report_success_rates_and_intervals_come_from_the_csv(quick):
    text = (quick / "report.md").read_text(encoding="utf-8")
    rows = _csv(quick / "learning.csv")
    groups = {}
    for r in rows:
        groups.setdefault((r["family"], r["n_states"], r["agent"]), []).append(float(r["success_rate"]))
    assert len(groups) == 2 * 2 * len(LABELS)
    for (family, n, agent), vals in groups.items():
        x = np.array(vals)
        half = stats.t.ppf(0.975, x.size - 1) * x.std(ddof=1) / np.sqrt(x.size)
        low, high = max(0.0, x.mean() - half), min(1.0, x.mean() + half)
        line = f"| {family} | {n} | {agent} | {x.size} | {x.mean():.2f} | {low:.2f}–{high:.2f} |"
        assert line in text, line


@pytest.mark.spec("AG-6")
def test_exponents_come_from_the_memory_csv(quick):
    mem = _csv(quick / "memory.csv")
    exps = json.loads((quick / "fits.json").read_text())["exponents"]
    text = (quick / "report.md").read_text(encoding="utf-8")
    for name in compare.MEMORY_AGENTS:
        rs = [r for r in mem if r["agent"] == name]
        assert len({r["seed"] for r in rs}) == compare.PRESETS["quick"]["memory_seeds"]
        for r in rs:  # net = traced less the overhead of a just-constructed learner
            assert int(r["traced_net_bytes"]) == int(r["traced_bytes"]) - int(r["overhead_bytes"]) > 0
        ns = sorted({int(r["n_states"]) for r in rs})
        mean = {
            f: [np.mean([float(r[f]) for r in rs if int(r["n_states"]) == n]) for n in ns]
            for f in ("bytes", "traced_net_bytes", "traced_bytes")
        }
        by_hand = {
            k: np.polyfit(np.log(ns), np.log(mean[f]), 1)[0]
            for k, f in (("dense", "bytes"), ("dense_traced_net", "traced_net_bytes"), ("dense_traced", "traced_bytes"))
        }
        for k, v in by_hand.items():
            assert exps[k][name] == pytest.approx(v)
        row = re.search(
            rf"^\| {name} \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \| ([0-9]+) \|$", text, re.M
        )
        assert row, name
        assert [float(x) for x in row.groups()[:3]] == [
            round(by_hand[k], 2) for k in ("dense", "dense_traced_net", "dense_traced")
        ]
    for k in ("dense", "dense_traced_net"):
        assert exps[k]["PARP"] > exps[k]["Improved PARP"] + 0.5  # O(MN²) against O(MN), by both measures


def test_the_figures_have_a_band_per_line(quick):
    curves = _csv(quick / "curves.csv")
    fig = compare.learning_figure(curves)
    try:
        assert len(fig.axes) == 2 * 2  # MDP and POMDP, two sizes
        for ax in fig.axes:
            assert len(ax.lines) == len(LABELS)
            assert len(ax.collections) == len(LABELS)  # one fill_between band per agent
        legend = [t.get_text() for t in fig.legends[0].get_texts()]
        assert set(legend) == LABELS
    finally:
        compare._save(fig, quick / "again.png")
    mem = _csv(quick / "memory.csv")
    exps = json.loads((quick / "fits.json").read_text())["exponents"]
    fig = compare.memory_figure(mem, exps)
    try:
        for ax, key in zip(fig.axes, ("dense", "dense_traced_net")):
            assert ax.get_xscale() == ax.get_yscale() == "log"
            assert len(ax.collections) == len(compare.MEMORY_AGENTS)
            texts = [t.get_text() for t in ax.get_legend().get_texts()]
            assert texts == [f"{n}: exponent {exps[key][n]:.2f}" for n in compare.MEMORY_AGENTS]
    finally:
        compare._save(fig, quick / "again.png")


def test_fixed_overhead_leaves_out_the_tables():
    agent = xol.ImprovedPARP(8, seed=0)  # undeclared: 16 rows to start with
    tables = sum(getattr(agent, name).nbytes for name in agent.TABLES)
    assert tables == 16 * 8 * 17  # IPARP-6: 17 bytes per rule
    # what the emptying leaves out is the tables' data.  tracemalloc varies by up to ~700 bytes from call to
    # call (interpreter allocations during unpickling), so each side is the least of several measurements and
    # the tables are made large enough (2,176 bytes) that leaving out none of them, or twice them, is far off
    least_traced = min(traced_bytes(agent) for _ in range(9))
    least_fixed = min(fixed_overhead(agent) for _ in range(9))
    assert abs(least_traced - least_fixed - tables) < 0.2 * tables
    fresh = [
        fixed_overhead(compare.make_agent(name, 2, seed, None)) for name in compare.MEMORY_AGENTS for seed in (0, 1)
    ]
    assert all(v > 0 for v in fresh)


def test_helpers():
    assert fit_exponent([10, 100, 1000], [3e2, 3e4, 3e6]) == pytest.approx(2.0)
    assert trials_to_90([0] * 50 + [1] * 50, 1.0) == 59  # window 10: 9 of 10 at trials 50..59
    assert trials_to_90([0] * 10, 0.0) == 0
    assert trials_to_90(list(np.ones(20, int)), 1.0) == 2
    assert compare.interval([0.7]) == (0.7, 0.7, 0.7)
    assert compare.standard_error([1.0, 3.0]) == pytest.approx(1.0)  # sd sqrt(2), over sqrt(2)
    assert compare.agent_names(["Improved PARP"], [0.0])[0][0] == "Improved PARP γ=0"


@pytest.mark.parametrize(
    "args,words",
    [
        (["--agents", "SARSA"], "unknown agents"),
        (["--gammas", "0,2"], "PL-4"),
        (["--sizes", "10,0"], "WLD-1"),
        (["--memory-sizes", "2"], "WLD-1"),
        (["--seeds", "0"], "--seeds"),
        (["--trials", "0"], "--trials"),
    ],
)
def test_bad_arguments_are_one_line_errors(args, words, tmp_path, capsys):
    try:  # a number refused at parse time exits like argparse does, with one line (CLI-1)
        status = cli.main(["compare", "--quick", "--out", str(tmp_path / "x"), *args])
    except SystemExit as exc:
        status = exc.code
    assert status == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1 and err.startswith("xol compare: ")
    assert not (tmp_path / "x").exists()  # nothing was started
