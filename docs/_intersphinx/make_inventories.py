"""Write the small, hand-curated intersphinx inventories of ``docs/_intersphinx/``.

The docs are built offline (the build machine reaches package registries
only), so Sphinx cannot download ``objects.inv`` from numpy.org,
networkx.org, gymnasium.farama.org or docs.python.org.  Instead each
project's inventory here lists the few objects these docs and xol's
docstrings refer to, each with the page and anchor it has on the project's
real site; ``docs/conf.py`` points ``intersphinx_mapping`` at the real base
URL with the local file as the inventory, so links go to the real pages and
the build is offline and deterministic.

Run ``python docs/_intersphinx/make_inventories.py`` after editing
``ENTRIES``; the ``.inv`` files are committed.  A reference to an object not
listed here fails the ``-W`` build (nitpicky), which is the signal to add it.

Format: Sphinx inventory version 2, one line per object,
``name domain:role priority uri dispname`` (``$`` in ``uri`` stands for the
name, ``-`` as ``dispname`` for the name itself), zlib-compressed.
"""

from __future__ import annotations

import zlib
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: project -> (display name, version, [(name, domain:role, uri, dispname)])
ENTRIES: dict[str, tuple[str, str, list[tuple[str, str, str, str]]]] = {
    "python": (
        "Python",
        "3.11",
        [
            ("None", "py:data", "library/constants.html#$", "-"),
            ("True", "py:data", "library/constants.html#$", "-"),
            ("False", "py:data", "library/constants.html#$", "-"),
            ("bool", "py:class", "library/functions.html#$", "-"),
            ("int", "py:class", "library/functions.html#$", "-"),
            ("float", "py:class", "library/functions.html#$", "-"),
            ("object", "py:class", "library/functions.html#$", "-"),
            ("str", "py:class", "library/stdtypes.html#$", "-"),
            ("bytes", "py:class", "library/stdtypes.html#$", "-"),
            ("list", "py:class", "library/stdtypes.html#$", "-"),
            ("tuple", "py:class", "library/stdtypes.html#$", "-"),
            ("dict", "py:class", "library/stdtypes.html#$", "-"),
            ("set", "py:class", "library/stdtypes.html#$", "-"),
            ("frozenset", "py:class", "library/stdtypes.html#$", "-"),
            ("range", "py:class", "library/stdtypes.html#$", "-"),
            ("callable", "py:function", "library/functions.html#$", "-"),
            ("ValueError", "py:exception", "library/exceptions.html#$", "-"),
            ("TypeError", "py:exception", "library/exceptions.html#$", "-"),
            ("contextlib.contextmanager", "py:function", "library/contextlib.html#$", "-"),
            ("collections.namedtuple", "py:function", "library/collections.html#$", "-"),
            ("collections.Counter", "py:class", "library/collections.html#$", "-"),
            ("pathlib.Path", "py:class", "library/pathlib.html#$", "-"),
            ("argparse.ArgumentParser", "py:class", "library/argparse.html#$", "-"),
            ("graphlib", "py:module", "library/graphlib.html#module-graphlib", "-"),
            ("graphlib.TopologicalSorter", "py:class", "library/graphlib.html#$", "-"),
            ("doctest", "py:module", "library/doctest.html#module-doctest", "-"),
            ("json", "py:module", "library/json.html#module-json", "-"),
            ("fractions.Fraction", "py:class", "library/fractions.html#$", "-"),
            ("enum.Enum", "py:class", "library/enum.html#$", "-"),
            ("math.fsum", "py:function", "library/math.html#$", "-"),
            ("os.replace", "py:function", "library/os.html#$", "-"),
            ("concurrent.futures.ProcessPoolExecutor", "py:class", "library/concurrent.futures.html#$", "-"),
            ("concurrent.futures", "py:module", "library/concurrent.futures.html#module-concurrent.futures", "-"),
            ("socket", "py:module", "library/socket.html#module-socket", "-"),
            ("threading.Thread", "py:class", "library/threading.html#$", "-"),
            ("math.isclose", "py:function", "library/math.html#$", "-"),
            ("tracemalloc", "py:module", "library/tracemalloc.html#module-tracemalloc", "-"),
            ("subprocess", "py:module", "library/subprocess.html#module-subprocess", "-"),
            ("http.server", "py:module", "library/http.server.html#module-http.server", "-"),
            ("iterable", "std:term", "glossary.html#term-iterable", "-"),
            ("sequence", "std:term", "glossary.html#term-sequence", "-"),
            ("generator", "std:term", "glossary.html#term-generator", "-"),
            ("hashable", "std:term", "glossary.html#term-hashable", "-"),
            ("mapping", "std:term", "glossary.html#term-mapping", "-"),
            ("bltin-boolean-values", "std:label", "library/stdtypes.html#bltin-boolean-values", "Boolean Values"),
        ],
    ),
    "numpy": (
        "NumPy",
        "2",
        [
            ("numpy", "py:module", "reference/index.html#module-numpy", "-"),
            ("numpy.ndarray", "py:class", "reference/generated/numpy.ndarray.html#$", "-"),
            ("numpy.dtype", "py:class", "reference/generated/numpy.dtype.html#$", "-"),
            ("numpy.uint8", "py:class", "reference/arrays.scalars.html#$", "-"),
            ("numpy.int64", "py:class", "reference/arrays.scalars.html#$", "-"),
            ("numpy.float64", "py:class", "reference/arrays.scalars.html#$", "-"),
            ("numpy.inf", "py:data", "reference/constants.html#$", "-"),
            ("numpy.nan", "py:data", "reference/constants.html#$", "-"),
            ("numpy.random.Generator", "py:class", "reference/random/generator.html#$", "-"),
            (
                "numpy.random.Generator.random",
                "py:method",
                "reference/random/generated/numpy.random.Generator.random.html#$",
                "-",
            ),
            ("numpy.random.default_rng", "py:function", "reference/random/generator.html#$", "-"),
            ("numpy.random.RandomState", "py:class", "reference/random/legacy.html#$", "-"),
            (
                "numpy.random.SeedSequence",
                "py:class",
                "reference/random/bit_generators/generated/numpy.random.SeedSequence.html#$",
                "-",
            ),
            ("array_like", "std:term", "glossary.html#term-array_like", "-"),
            ("arrays.scalars", "std:label", "reference/arrays.scalars.html#arrays-scalars", "Scalars"),
        ],
    ),
    "networkx": (
        "NetworkX",
        "3",
        [
            ("networkx", "py:module", "reference/index.html#module-networkx", "-"),
            ("networkx.Graph", "py:class", "reference/classes/graph.html#$", "-"),
            ("networkx.DiGraph", "py:class", "reference/classes/digraph.html#$", "-"),
            ("networkx.MultiDiGraph", "py:class", "reference/classes/multidigraph.html#$", "-"),
            (
                "networkx.algorithms.dag.topological_generations",
                "py:function",
                "reference/algorithms/generated/networkx.algorithms.dag.topological_generations.html#$",
                "-",
            ),
            (
                "networkx.algorithms.components.strongly_connected_components",
                "py:function",
                "reference/algorithms/generated/networkx.algorithms.components.strongly_connected_components.html#$",
                "-",
            ),
            (
                "networkx.algorithms.shortest_paths.generic.has_path",
                "py:function",
                "reference/algorithms/generated/networkx.algorithms.shortest_paths.generic.has_path.html#$",
                "-",
            ),
        ],
    ),
    "gymnasium": (
        "Gymnasium",
        "1",
        [
            ("gymnasium", "py:module", "index.html#module-gymnasium", "-"),
            ("gymnasium.Env", "py:class", "api/env/#$", "-"),
            # the class's own module path, which autodoc shows as a base class
            ("gymnasium.core.Env", "py:class", "api/env/#gymnasium.Env", "gymnasium.Env"),
            ("gymnasium.Env.reset", "py:method", "api/env/#$", "-"),
            ("gymnasium.Env.step", "py:method", "api/env/#$", "-"),
            ("gymnasium.Env.render", "py:method", "api/env/#$", "-"),
            ("gymnasium.Wrapper", "py:class", "api/wrappers/#$", "-"),
            ("gymnasium.make", "py:function", "api/registry/#$", "-"),
            ("gymnasium.register", "py:function", "api/registry/#$", "-"),
            ("gymnasium.spaces.Space", "py:class", "api/spaces/#$", "-"),
            ("gymnasium.spaces.Discrete", "py:class", "api/spaces/fundamental/#$", "-"),
            ("gymnasium.spaces.Box", "py:class", "api/spaces/fundamental/#$", "-"),
            ("gymnasium.utils.env_checker.check_env", "py:function", "api/utils/#$", "-"),
        ],
    ),
    # Not asked for by issue 7, but the soccer simulator's classes derive
    # from PettingZoo's and its docstrings name pymunk's joints.
    "pettingzoo": (
        "PettingZoo",
        "1",
        [
            ("pettingzoo.utils.env.ParallelEnv", "py:class", "api/parallel/#$", "-"),
            ("pettingzoo.ParallelEnv", "py:class", "api/parallel/#pettingzoo.utils.env.ParallelEnv", "-"),
        ],
    ),
    "scipy": (
        "SciPy",
        "1",
        [
            ("scipy.ndimage.label", "py:function", "reference/generated/scipy.ndimage.label.html#$", "-"),
            ("scipy.stats.t", "py:data", "reference/generated/scipy.stats.t.html#$", "-"),
        ],
    ),
    "pymunk": (
        "Pymunk",
        "7",
        [
            ("pymunk", "py:module", "pymunk.html#module-pymunk", "-"),
            ("pymunk.Space", "py:class", "pymunk.html#$", "-"),
            ("pymunk.Body", "py:class", "pymunk.html#$", "-"),
            ("pymunk.Circle", "py:class", "pymunk.html#$", "-"),
            ("pymunk.Segment", "py:class", "pymunk.html#$", "-"),
            ("pymunk.PivotJoint", "py:class", "pymunk.constraints.html#$", "-"),
            ("pymunk.GearJoint", "py:class", "pymunk.constraints.html#$", "-"),
        ],
    ),
}


def render(project: str, version: str, entries: list[tuple[str, str, str, str]]) -> bytes:
    """The bytes of one inventory file, entries sorted so the output is deterministic."""
    header = (
        "# Sphinx inventory version 2\n"
        f"# Project: {project}\n"
        f"# Version: {version}\n"
        "# The remainder of this file is compressed using zlib.\n"
    ).encode()
    body = "".join(f"{name} {role} -1 {uri} {disp}\n" for name, role, uri, disp in sorted(entries))
    return header + zlib.compress(body.encode(), 9)


def main() -> None:
    for key, (project, version, entries) in ENTRIES.items():
        path = HERE / f"{key}.inv"
        path.write_bytes(render(project, version, entries))
        print(f"wrote {path} ({len(entries)} objects)")


if __name__ == "__main__":
    main()
