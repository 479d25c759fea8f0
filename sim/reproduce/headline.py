"""What the committed reproduction finds, one sentence per reading of PRJ's state mark (REP-21, RI-17).

The ``marks`` study (STU-7) holds the paper's full protocol under §2.1's
mark (its baseline, the committed ``full/`` run) and under Fig. 2 as written
(its row ``mark-fig2-literal``, the reproduction's reading, REP-20).  This
module reads both from the repository's job files and says, per reading,
which claims hold: the sentences ``make demo``, the README and the docs'
front page give, computed, never pasted.  A reading still running is judged
on the seeds whose every arm the claims read has finished, and says how
many those are.

Glossary: a *reading* is a row of the ``marks`` study; a seed is *complete*
in a row when every (method, γ) arm of the row that the claims read
(:data:`~xol.sim.reproduce.analysis.CLAIMED_METHODS`: all but PARP's) has its
job finished.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .analysis import CLAIMED_METHODS, collect, evaluate_claims
from .store import finished_jobs
from .study import Study, borrowed_methods, study, variant_experiment
from .verdicts import Claim

__all__ = ["EXAMPLES", "READINGS", "Reading", "reading", "readings", "sentence"]

#: The committed results of the repository (absent from an installed wheel, RI-18).
EXAMPLES = Path(__file__).resolve().parent / "example"

#: The rows of the ``marks`` study, in the order the sentences give them: (row, the reading in words).
READINGS = (
    ("mark-fig2-literal", "Fig. 2 as written (the reproduction's reading)"),
    ("default", "§2.1's definition (the learners' default)"),
)


@dataclass(frozen=True)
class Reading:
    """One reading's verdicts on the committed runs (REP-21)."""

    #: The study row, ``"default"`` or ``"mark-fig2-literal"``.
    row: str
    #: The reading in words.
    words: str
    #: The seeds whose every arm the claims read has finished.
    complete: int
    #: The study's seeds.
    seeds: int
    #: The claims judged on the complete seeds (REP-15), Holm-adjusted across the six.
    claims: tuple[Claim, ...]


def _complete_results(st: Study, out: Path, row: str) -> tuple[dict, int]:
    """The row's finished jobs (its own and those it borrows) on its complete seeds, and how many seeds those are."""
    v = st.variant(row)
    results = finished_jobs(out / row, variant_experiment(st, v))
    borrowed = borrowed_methods(st, v)
    if borrowed:
        base = variant_experiment(st, st.variants[0]).replace(methods=borrowed)
        results.update(finished_jobs(out / "default", base))
    every = variant_experiment(st, v, borrowed=False)
    arms = {arm for arm in every.arms() if arm[0] in CLAIMED_METHODS}  # PARP's arm is no claim's (REP-21)
    complete = [s for s in st.base.seeds if {(j.method, j.gamma) for j in results if j.seed == s} >= arms]
    keep = set(complete)
    return {j: r for j, r in results.items() if j.seed in keep and j.method in CLAIMED_METHODS}, len(complete)


def reading(row: str, out: Path | str = EXAMPLES / "marks") -> Reading:
    """The verdicts of one row of the ``marks`` study, read from ``out`` (REP-21).

    Raises
    ------
    FileNotFoundError
        If ``out`` is not there (an installed package carries no results).
    """
    out = Path(out)
    if not (out / "study.json").exists():
        raise FileNotFoundError(f"no marks study in {out}: the committed results live in the repository")
    st = study("marks")
    results, complete = _complete_results(st, out, row)
    words = dict(READINGS)[row]
    if not complete:
        return Reading(row, words, 0, len(st.base.seeds), ())
    exp = variant_experiment(st, st.variant(row), borrowed=False)
    exp = exp.replace(methods=tuple(m for m in exp.methods if m in CLAIMED_METHODS))
    claims = tuple(evaluate_claims(collect(exp.replace(seeds=tuple(sorted({j.seed for j in results}))), results)))
    return Reading(row, words, complete, len(st.base.seeds), claims)


def readings(out: Path | str = EXAMPLES / "marks") -> list[Reading]:
    """Both readings, Fig. 2 as written first (REP-21)."""
    return [reading(row, out) for row, _ in READINGS]


#: A verdict in a sentence: (said of one claim, said of several).
_SAID = {
    "confirmed": ("holds", "hold"),
    "not supported": ("does not hold", "do not hold"),
    "inconclusive": ("is undecided", "are undecided"),
    "too few seeds": ("has too few seeds", "have too few seeds"),
    "not tested": ("is not tested", "are not tested"),
}


def sentence(r: Reading) -> str:
    """One sentence: under which reading, on how many seeds, which claims hold, with C2's difference (REP-21).

    The verdicts are Holm's across the six claims where there is one (REP-15a), else the raw ones.
    """
    if not r.claims:
        return f"Under {r.words}: no seed has finished every arm yet (0 of {r.seeds})."
    verdict = {c.id: (c.holm or c.verdict) for c in r.claims}
    groups: dict[str, list[str]] = {}
    for cid, v in verdict.items():
        groups.setdefault(v, []).append(cid)
    said = "; ".join(f"{', '.join(ids)} {_SAID[v][len(ids) > 1]}" for v, ids in groups.items())
    seeds = f"{r.complete} seeds" if r.complete == r.seeds else f"{r.complete} of {r.seeds} seeds so far"
    c2 = next(c for c in r.claims if c.id == "C2")
    key = next((p for p in c2.rows if p.decides), None)
    diff = ""
    if key is not None and key.comparison is not None:
        d = key.comparison
        diff = f" (C2: Improved PARP γ = 0.8 − PAPS, {d.mean:+.1f} pp [{d.low:+.1f}, {d.high:+.1f}])"
    return f"Under {r.words}, on {seeds}: {said}{diff}."


#: The lines around the generated block in README.md (REP-21).
BEGIN, END = (
    "<!-- headline: generated by python -m xol.sim.reproduce.headline --write README.md -->",
    "<!-- /headline -->",
)


def markdown(rs: list[Reading] | None = None) -> str:
    """The sentences as a markdown list, with a line on where they come from (REP-21)."""
    rs = readings() if rs is None else rs
    lines = [f"- {sentence(r)}" for r in rs]
    lines.append(
        "\n*Computed from the `marks` study's job files (`sim/reproduce/example/marks/`): the paper's full "
        'protocol, 100 seeds, under each reading of PRJ\'s "penalty state" (spec/core.md I-3). C1 PAPS cannot '
        "learn; C2 Improved PARP does better than PAPS; C3 γ = 0.8 is best; C4 Improved PARP learns faster than "
        "Q-learning; C5 learning shows in the TimeOut rate; C6 it does not show in the miss rate (REP-15).*"
    )
    return "\n".join(lines)


def replace_block(text: str, block: str) -> str:
    """``text`` with what lies between :data:`BEGIN` and :data:`END` replaced by ``block``.

    Raises
    ------
    ValueError
        If the markers are missing.
    """
    try:
        head, rest = text.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
    except ValueError:
        raise ValueError(f"the markers {BEGIN!r} and {END!r} are missing") from None
    return f"{head}{BEGIN}\n{block}\n{END}{tail}"


def main(argv: list[str] | None = None) -> int:
    """``python -m xol.sim.reproduce.headline [--write FILE]``: print the sentences, or write them into FILE."""
    import argparse

    p = argparse.ArgumentParser(prog="python -m xol.sim.reproduce.headline", description=__doc__.split("\n\n")[0])
    p.add_argument("--write", metavar="FILE", type=Path, help="replace FILE's generated block (README.md)")
    a = p.parse_args(argv)
    block = markdown()
    if a.write is None:
        print(block)
        return 0
    a.write.write_text(replace_block(a.write.read_text(encoding="utf-8"), block), encoding="utf-8")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
