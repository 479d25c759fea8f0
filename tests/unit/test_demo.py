"""``make demo`` says what each part shows before it runs it (issue 31)."""

import pytest

from xol import demo


@pytest.mark.spec("CLI-2")
def test_every_part_is_introduced_in_one_line(capsys):
    assert demo.main(["--no-reproduce"]) == 0
    out = capsys.readouterr().out
    assert "Part 1:" in out and "Part 2:" in out
    for title, what, _ in demo.PARTS[:1]:  # the conformance part runs; the reproduction is skipped
        head = f"== {title} ==\n{what}"
        assert head in out and what.count("\n") == 0
    assert "quick reproduction" not in out
