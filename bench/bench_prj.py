"""PRJ and the detour functions: linear time, and the speed-up over the spec form.

Issue 2's figures: ``prj`` time per transition on generated graphs of 10^4,
10^5 and 10^6 transitions (should stay within 1.5x across sizes), its
speed-up over ``spec_forms.prj`` at 10^5 (should be at least 50x), and the
time of ``detour_free_path``, ``detours`` and ``rational_rules`` on an
episode of 10^6 rules (should be under 2 s each).
"""

from __future__ import annotations

import gc
import time

import numpy as np

import xol
from xol import spec_forms


def graph(n_transitions: int, seed: int = 0, actions: int = 4, branching: int = 3, width: int = 50):
    """A layered random graph with ``n_transitions`` recorded transitions.

    The states form layers of ``width`` states (so every size is the same
    family, only deeper); each state has ``actions`` rules and
    each rule leads to ``branching`` random states of the next layer.  In the
    last layer 90 % of the rules are penalised directly; 10 % of all rules
    are irrational.  Marks then propagate back through many layers, the case
    where iterating the definitions (the spec form) is slow and the worklist
    is not.
    """
    rng = np.random.default_rng(seed)
    n_rules = n_transitions // branching
    layers = max(2, n_rules // actions // width)
    n_states = width * layers
    T = {}
    for s in range(n_states):
        layer = s // width
        nxt = (layer + 1) * width
        for a in range(actions):
            T[(s, a)] = set(rng.integers(nxt, nxt + width, size=branching).tolist()) if layer + 1 < layers else set()
    rules = list(T)
    last = [r for r in rules if r[0] // width == layers - 1]
    penalized = {r for r in last if rng.random() < 0.9}
    irrational = {r for r in rules if rng.random() < 0.1}
    return T, penalized, irrational


def best_of(f, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    print("prj: time per rule+transition (best of 3); 'frozen': the input graph moved out of the")
    print("cyclic GC's reach with gc.freeze(), so CPython's collections of the caller's heap are not counted")
    per, per_frozen = {}, {}
    for n in (10**4, 10**5, 10**6):
        T, pen, irr = graph(n)
        size = sum(len(s) for s in T.values()) + len(T)
        t = best_of(lambda T=T, pen=pen, irr=irr: xol.prj(T, pen, irr))
        gc.freeze()
        t_frozen = best_of(lambda T=T, pen=pen, irr=irr: xol.prj(T, pen, irr))
        gc.unfreeze()
        j = xol.prj(T, pen, irr)
        per[n], per_frozen[n] = t / size, t_frozen / size
        print(
            f"  {n:>9,} transitions ({size:,} rules+transitions): {t:7.3f} s = {per[n] * 1e9:4.0f} ns each, "
            f"frozen {per_frozen[n] * 1e9:4.0f} ns; {len(j.rules):,} penalty rules, {len(j.states):,} penalty states"
        )
    for name, d in (("default GC", per), ("frozen", per_frozen)):
        print(
            f"  {name}: max/min time per rule+transition across sizes = "
            f"{max(d.values()) / min(d.values()):.2f} (target <= 1.5)"
        )

    T, pen, irr = graph(10**5)
    t_fast = best_of(lambda: xol.prj(T, pen, irr))
    t0 = time.perf_counter()
    slow = spec_forms.prj(T, pen, irr)
    t_spec = time.perf_counter() - t0
    assert slow == xol.prj(T, pen, irr), "spec form and efficient form disagree"
    print(f"  at 10^5: prj {t_fast:.3f} s, spec form {t_spec:.1f} s: {t_spec / t_fast:.0f}x faster (target >= 50x)")

    print("detours on one episode of 10^6 rules (200 states, 4 actions)")
    rng = np.random.default_rng(1)
    ep = list(zip(rng.integers(0, 200, 10**6).tolist(), rng.integers(0, 4, 10**6).tolist()))
    for f in (xol.detour_free_path, xol.detours, xol.rational_rules):
        t = best_of(lambda f=f: f(ep), repeat=2)
        print(f"  {f.__name__:<17} {t:6.3f} s (target < 2 s)")


if __name__ == "__main__":
    main()
