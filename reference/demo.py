"""``make demo``: the worked examples of the spec, printed as readable text.

Part 1 walks the paper's Fig. 1 episodes through detours and rationality;
part 2 runs PRJ and PRJ[episode] on a small graph.  Later parts (the
conformance suite, the quick reproduction) are added by their own modules
and run when they are installed.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from . import classify, detour_free_path, detours, prj, prj_episode, rational_rules, split_episodes

__all__ = ["main", "fig1", "prj_example"]


def _rule(r) -> str:
    return f"{r[0]}{r[1]}"


def _rules(rs) -> str:
    return "{" + ", ".join(sorted(map(_rule, rs))) + "}"


def fig1(out=print) -> None:
    """Print the Fig. 1 episodes with their path, detours and rational rules."""
    history = [
        ("x", "b"),
        ("x", "a"),
        ("y", "a"),
        ("z", "a"),
        ("y", "b"),
        "reward",
        ("x", "a"),
        ("z", "a"),
        ("y", "b"),
        "reward",
    ]
    out("Fig. 1 (paper §2.1): the selections xb xa ya za yb (reward) xa za yb (reward)")
    episodes = [e for e, _ in split_episodes(history)]
    for k, ep in enumerate(episodes, 1):
        text = "·".join(map(_rule, ep))
        path = detour_free_path(ep)
        ds = detours(ep)
        out(f"  episode {k}: {text}")
        out(f"    states            {' '.join(str(s) for s, _ in ep)}")
        out(f"    detour-free path  positions {path} = {'·'.join(_rule(ep[p]) for p in path)}   (DET-1..3)")
        out(f"    detours           {ds} = {['·'.join(map(_rule, ep[i:j])) for i, j in ds]}   (DET-4)")
        out(f"    rational rules    {_rules(rational_rules(ep))}   (RAT-1)")
        c = classify(episodes[:k])
        out(
            f"    after {k} episode(s): rational {_rules(c.rational)}, "
            f"irrational {_rules(c.irrational)}   (RAT-2, RAT-3)"
        )
    out("")


def prj_example(out=print) -> None:
    """Print PRJ and PRJ[episode] on the small graph of spec §5-§7."""
    T = {("w", "a"): {"x"}, ("x", "a"): {"y"}, ("x", "b"): {"w"}, ("y", "a"): {"z"}, ("z", "a"): set()}
    out("PRJ (paper Fig. 2, spec §6) on the transitions")
    for r, succ in T.items():
        out(f"    {_rule(r)} -> {sorted(succ) if succ else '(penalty)'}")
    j = prj(T, penalized={("z", "a")})
    out(f"  za penalised directly:   penalty rules {_rules(j.rules)}, penalty states {sorted(j.states)}")
    out("    z knows only za; y knows only ya, which leads to z; x keeps xb, so x is safe (PEN-4)")
    j2 = prj(T, penalized={("z", "a")}, irrational={("x", "b")})
    out(f"  and xb irrational:       penalty rules {_rules(j2.rules)}, penalty states {sorted(j2.states)}")
    ep = [("w", "a"), ("x", "a"), ("y", "a"), ("z", "a")]
    known = set(T)
    out("PRJ[episode] (paper §2.2, spec §7) on the penalty-ended episode wa·xa·ya·za")
    out(f"  known rules {_rules(known)}:  judged {_rules(prj_episode(ep, known))}")
    out(f"  with xb irrational:       judged {_rules(prj_episode(ep, known, irrational={('x', 'b')}))}")
    out("")


#: The quick reproduction, the one part that ``--no-reproduce`` skips.
REPRODUCE = "xol.sim.reproduce.cli:run_demo"

#: Further demo parts: (title, what it shows in one line, "module:function"), run if importable.
PARTS = [
    (
        "conformance suite against the reference adapter",
        "every language-neutral vector run through the protocol, as another language's implementation would be "
        "(about half a minute)",
        "xol.conformance.runner:run_demo",
    ),
    (
        "quick reproduction of the paper's experiments",
        "the soccer pass task, 4 seeds, the learners against each other and the paper's six claims; it shows "
        "that everything runs, not what the paper's claims come to (about 5 minutes on 2 cores)",
        REPRODUCE,
    ),
]


def main(argv: list[str] | None = None) -> int:
    """Run every part of the demo; exit non-zero if a part fails.  ``--help`` only prints what it does (CLI-2)."""
    parser = argparse.ArgumentParser(
        prog="xol demo",
        description="Print the worked examples of spec/core.md, then run the conformance suite "
        "against the reference and the quick reproduction (minutes; it writes results/ in the current folder).",
    )
    parser.add_argument(
        "--no-reproduce", action="store_true", help="skip the quick reproduction (it needs the sim extra and minutes)"
    )
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    print("xol demo: the worked examples of spec/core.md\n")
    print("Part 1: the paper's Fig. 1 episodes, their detours and which rules are rational (spec/core.md §3-§4).")
    fig1()
    print("Part 2: PRJ and PRJ[episode], which rules lead to a penalty (spec/core.md §5-§7).")
    prj_example()
    status = 0
    for title, what, target in PARTS:
        if args.no_reproduce and target == REPRODUCE:
            continue
        module_name, func = target.split(":")
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError:
            continue
        if not hasattr(module, func):
            continue
        print(f"== {title} ==\n{what}", flush=True)
        status |= int(getattr(module, func)() or 0)
    return status


if __name__ == "__main__":
    sys.exit(main())
