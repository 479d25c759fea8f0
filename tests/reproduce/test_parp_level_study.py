"""The study ``parp-level``: PARP's two surviving readings of its level on the paper's task (STU-8, L-3)."""

import numpy as np
import pytest

from xol.sim.reproduce import PRESETS
from xol.sim.reproduce.analysis import Rates
from xol.sim.reproduce.beyond_claims import evaluate_levels
from xol.sim.reproduce.study import study, variant_experiment


@pytest.mark.spec("STU-8")
def test_the_baseline_is_the_full_presets_parp_arm_and_the_row_changes_only_the_level():
    st = study("parp-level")
    base, row = (variant_experiment(st, v) for v in st.variants)
    assert st.claims == "levels"
    assert base.methods == row.methods == ("parp",)
    assert base.seeds == tuple(range(20))
    # the baseline states the point estimate, the default when the study ran: its results keep the digest of
    # the full preset's PARP arm then (REP-3b); the row is the full preset's PARP arm now
    assert dict(((m, k), v) for m, k, v in base.job.learner)[("parp", "level")] == "point"
    assert base.job.legacy_digests("parp") == PRESETS["full"].job.legacy_digests()
    assert row.job.digest() == PRESETS["full"].job.digest()
    assert dict(((m, k), v) for m, k, v in row.job.learner)[("parp", "level")] == "wilson-lower"
    assert row.job.replace(learner=base.job.learner).digest() == base.job.digest()  # nothing else differs


def _parp(late_success):
    """Rates of a PARP-only sweep whose success is ``late_success[i]`` in every block of seed ``i``."""
    exp = PRESETS["full"].replace(methods=("parp",), gammas=(), seeds=(0, 1, 2, 3))
    arm = {}
    for name in ("success", "timeout", "miss", "short_pass"):
        v = np.array(late_success if name == "success" else [0.0] * 4, dtype=float)
        arm[name] = np.repeat(v[:, None], exp.job.blocks, axis=1)
    return Rates(exp, exp.seeds, {("parp", None): arm}, {})


@pytest.mark.spec("STU-8", "REP-15")
def test_equal_readings_confirm_both_questions():
    # point − lower per seed: +1, −1, +1, −1; mean 0, s = 1.155, t(3) = 3.182, interval ±1.84 pp, inside δ = 5
    claims = {c.id: c for c in evaluate_levels(_parp([80, 82, 78, 80]), _parp([79, 83, 77, 81]))}
    assert claims["L1@parp"].verdict == "confirmed"
    assert claims["L2@parp"].verdict == "confirmed"


@pytest.mark.spec("STU-8", "REP-15")
def test_a_better_point_estimate_refutes_l1():
    # point − lower per seed: 30, 31, 29, 28 pp: L1's low end above 0, L2's high end far below δ
    claims = {c.id: c for c in evaluate_levels(_parp([90, 92, 88, 90]), _parp([60, 61, 59, 62]))}
    assert claims["L1@parp"].verdict == "not supported"
    assert claims["L2@parp"].verdict == "confirmed"


def test_a_row_without_parp_is_not_tested():
    claims = evaluate_levels(_parp([1, 2, 3, 4]), Rates(PRESETS["full"], (0, 1, 2, 3), {}, {}))
    assert [c.verdict for c in claims] == ["not tested", "not tested"]
