"""The ``xol`` command line: one entry point, subcommands loaded on demand.

Each subcommand lives beside the code it drives and exposes ``main(argv)``;
this module only dispatches, so the reference core imports no CLI code.

Every error of every subcommand is one line on stderr and exit status 2
(CLI-1): the dispatcher turns a usage error of ``argparse`` into one line
(``xol compare: error: argument --seeds: ...; see xol compare --help``), and
a :class:`~xol.SpecError` or an ``OSError`` (an unwritable ``--out``, a
missing folder) that a subcommand lets through into one line naming the
clause or the path.  ``whole`` and ``finite`` are ``argparse`` types that
refuse bad numbers at parse time.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import math
import sys

from .errors import SpecError, check_whole, show

__all__ = ["main", "SUBCOMMANDS", "whole", "finite", "one_line_errors", "error_line"]

#: subcommand name -> ("module:function", one-line help)
SUBCOMMANDS: dict[str, tuple[str, str]] = {
    "demo": ("xol.demo:main", "print the worked examples of the spec"),
    "spec-index": ("xol.clauses:main", "write or check the machine-readable clause index"),
    "compare": ("xol.sim.compare:main", "PARP against Improved PARP on generated worlds"),
    "coincide": ("xol.sim.coincide:main", "§3.3: Improved PARP at γ = 0 against PARP, and why they differ"),
    "vectors": ("xol.conformance.vectors_cli:main", "generate or check the conformance vectors"),
    "conform": ("xol.conformance.runner:main", "validate an implementation against the vectors"),
    "soccer": ("xol.sim.soccer.cli:main", "run and render trials of the soccer pass task"),
    "keepaway": ("xol.sim.keepaway.cli:main", "run and report the keepaway experiment (3 vs 2, learners against time)"),
    "reproduce": ("xol.sim.reproduce.cli:main", "reproduce the paper's experiments"),
}


def _usage() -> str:
    lines = ["usage: xol COMMAND [ARGS...]", "", "commands:"]
    width = max(map(len, SUBCOMMANDS))
    for name, (_, text) in SUBCOMMANDS.items():
        lines.append(f"  {name.ljust(width)}  {text}")
    return "\n".join(lines)


def whole(low: int = 0):
    """An ``argparse`` type: a whole number ``>= low`` (CLI-1).

    >>> whole(1)("3")
    3
    """

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
        try:
            return check_whole(value, "CLI-1", "the value", low=low)
        except SpecError:
            raise argparse.ArgumentTypeError(f"must be at least {low}, got {value}") from None

    parse.__name__ = f"whole number >= {low}"
    return parse


def finite(low: float = -math.inf, high: float = math.inf):
    """An ``argparse`` type: a finite real in ``[low, high]`` (CLI-1).

    >>> finite(0, 1)("0.25")
    0.25
    """

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not math.isfinite(value) or not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must be a finite number in [{low:g}, {high:g}], got {text}")
        return value

    parse.__name__ = "number"
    return parse


@contextlib.contextmanager
def one_line_errors():
    """While a subcommand parses its arguments, make ``argparse`` usage errors one line (CLI-1).

    ``ArgumentParser.error`` prints the usage and the message on two or
    more lines; here it prints ``PROG: error: MESSAGE; see PROG --help`` and
    exits with status 2, as argparse does.  Restored on exit.
    """
    original = argparse.ArgumentParser.error

    def error(self: argparse.ArgumentParser, message: str):
        text = " ".join(message.split())
        self.exit(2, f"{self.prog}: error: {text}; see {self.prog} --help\n")

    argparse.ArgumentParser.error = error
    try:
        yield
    finally:
        argparse.ArgumentParser.error = original


def main(argv: list[str] | None = None) -> int:
    """Dispatch ``xol COMMAND ...`` to the subcommand's ``main(argv)``; every error one line, status 2 (CLI-1)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in {"-h", "--help"}:
        print(_usage())
        return 0
    name, rest = argv[0], argv[1:]
    if name not in SUBCOMMANDS:
        print(
            f"xol: unknown command {show(name)}; choose from {', '.join(SUBCOMMANDS)} (see xol --help)", file=sys.stderr
        )
        return 2
    target, _ = SUBCOMMANDS[name]
    module_name, func_name = target.split(":")
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        print(f"xol {name}: not available ({exc}); install the extra that provides it", file=sys.stderr)
        return 2
    try:
        with one_line_errors():
            result = getattr(module, func_name)(rest)
    except (SpecError, OSError) as exc:
        print(error_line(f"xol {name}", exc), file=sys.stderr)
        return 2
    except ModuleNotFoundError as exc:  # an optional dependency the command needs only now (CLI-1)
        print(f"xol {name}: not available: {exc}", file=sys.stderr)
        return 2
    return int(result or 0)


def error_line(prog: str, exc: SpecError | OSError) -> str:
    """The one line a command prints for a :class:`~xol.SpecError` or an ``OSError`` (CLI-1).

    >>> error_line("xol reproduce", FileNotFoundError(2, "No such file or directory", "/nowhere"))
    "xol reproduce: [CLI-1] cannot use '/nowhere': No such file or directory"
    """
    if isinstance(exc, OSError):
        where = f" {show(exc.filename)}" if exc.filename else ""
        return f"{prog}: [CLI-1] cannot use{where}: {exc.strerror or exc}"
    return f"{prog}: {' '.join(str(exc).split())}"


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
