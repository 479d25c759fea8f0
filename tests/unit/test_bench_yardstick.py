"""The learner benchmark's yardstick does the same work as ``xol.ImprovedPARP`` (issue 13's plain-dict baseline).

Its rate is a ratio's denominator only while it selects what the learner
selects with its defaults; a change of a default (such as the known rules
of KNOW-1) must reach it too.
"""

import pytest

from bench.bench_learners import same_actions


@pytest.mark.spec("KNOW-1", "IPARP-1")
def test_the_plain_dict_yardstick_selects_what_improved_parp_selects():
    assert same_actions(episodes=400)
