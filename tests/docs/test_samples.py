"""The sample outputs of the conformance pages are what their commands print now (issue 30, CONF-3, CONF-8).

``docs/samples.py`` says what each ``<!-- sample: NAME -->`` block runs and
writes the blocks (``python -m docs.samples``); this test runs every sample
again and compares, only the seconds of the timing line masked.  A stale
count, version or message fails it.
"""

from __future__ import annotations

import shutil

import pytest

from docs import samples

pytestmark = pytest.mark.xdist_group("docs-blocks")

CASES = [(page, name, body) for page in samples.PAGES for name, body in samples.samples_of(page)]


def test_the_pages_mark_their_samples():
    names = {name for _, name, _ in CASES}
    assert names == set(samples.SAMPLES), "every sample is on a page, and every marked block is a sample"


@pytest.mark.spec("CONF-3", "CONF-4", "CONF-8", "CONF-10")
@pytest.mark.parametrize(("page", "name", "body"), CASES, ids=[f"{p}:{n}" for p, n, _ in CASES])
def test_a_sample_is_what_its_command_prints(page, name, body):
    if shutil.which("node") is None and "node" in " ".join(samples.SAMPLES[name].args):
        pytest.skip("node is not installed: the JavaScript implementation cannot run")
    got = samples.output(name)
    assert samples.masked(body) == samples.masked(got), f"{page}: sample {name} is stale; run python -m docs.samples"


def test_the_mask_hides_only_the_seconds():
    assert samples.masked("12 vectors in 3.25 s\n") == samples.masked("12 vectors in 0.50 s\n")
    assert samples.masked("12 vectors in 3.25 s\n") != samples.masked("13 vectors in 3.25 s\n")


@pytest.mark.spec("CONF-8")
def test_a_value_failure_names_the_clauses_and_the_description():
    text = samples.output("py-broken-detours")
    assert "exit status 1" in text
    fail = next(line for line in text.splitlines() if line.startswith("FAIL "))
    assert "$.result." in fail and "DET-" in fail and "[" in fail
