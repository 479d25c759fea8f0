"""The yardstick of the learner benchmarks: Improved PARP written as a plain-Python dict learner.

A dict maps each observation to its row of four lists (``N``, ``Np``,
PS[+] weight, class); the policy is computed from the row at every step
and PRJ[episode] runs with a worklist, all in plain Python.  With the same
generator it selects the same actions as :class:`xol.ImprovedPARP` with
its defaults (``bench_learners`` checks it on the benchmark's loop), so the
two do the same work and their rates compare.
"""

import math


class DictImprovedPARP:
    """Improved PARP in plain Python: a dict from observation to its row of lists, the policy computed at each step."""

    def __init__(self, M, rng, gamma=0.8, ratio=None):
        self.M, self.rng, self.gamma = M, rng, gamma
        self.ratio = 1.0 / M if ratio is None else ratio
        self.rows = {}  # observation -> [N, Np, w, cls], lists of M
        self.trace = []

    def _row(self, s):
        row = self.rows.get(s)
        if row is None:
            M = self.M
            row = self.rows[s] = [[0] * M, [0] * M, [0.0] * M, [0] * M]
        return row

    def act(self, s):
        n, npen, w, cls = self._row(s)
        M, gamma = self.M, self.gamma
        levels = [p / k if k else 0.0 for p, k in zip(npen, n)]
        cand = [a for a in range(M) if cls[a] == 2 and not levels[a] > gamma]
        if cand:
            total = math.fsum([w[a] for a in cand])
            probs = [0.0] * M
            for a in cand:
                probs[a] = w[a] / total if total else 1.0 / len(cand)
        else:
            low = min(levels)
            ties = [v == low for v in levels]
            p = 1.0 / sum(ties)
            probs = [p if t else 0.0 for t in ties]
        u = self.rng.random()
        c = 0.0
        for a, p in enumerate(probs):
            if p > 0.0:
                c += p
                ai = a
                if u < c:
                    break
        n[ai] += 1
        self.trace.append((s, ai))
        return ai

    def end_episode(self, outcome):
        trace, self.trace = self.trace, []
        W, rows, M = len(trace), self.rows, self.M
        if outcome == "reward":
            for i, (s, a) in enumerate(trace):
                rows[s][2][a] += 1.0 * self.ratio ** (W - 1 - i)
            last = {s: i for i, (s, _) in enumerate(trace)}
            p = last[trace[0][0]]
            path = {trace[p]}
            while p != W - 1:
                p = last[trace[p + 1][0]]
                path.add(trace[p])
            for r in set(trace):
                cls = rows[r[0]][3]
                if r in path:
                    cls[r[1]] = 2
                elif cls[r[1]] == 0:
                    cls[r[1]] = 1
            return
        # PRJ[episode] with a worklist: live rules per state, states that lead on.  Every action
        # at a met state is known (KNOW-1): one neither irrational nor of PL > gamma is live.
        live, settled = {}, set()
        for s in {s for s, _ in trace}:
            n, npen, _, cls = rows[s]
            count = 0
            for a in range(M):
                if cls[a] == 1 or (n[a] and npen[a] / n[a] > self.gamma):
                    settled.add((s, a))
                else:
                    count += 1
            live[s] = count
        last = trace[-1]
        judged = {last}
        if last not in settled:
            live[last[0]] -= 1
        queue = [s for s, c in live.items() if c == 0]
        done = set()
        while queue:
            s = queue.pop()
            if s in done:
                continue
            done.add(s)
            for i in range(W - 1):
                if trace[i + 1][0] == s and trace[i] not in judged:
                    r = trace[i]
                    judged.add(r)
                    if r not in settled:
                        live[r[0]] -= 1
                        if live[r[0]] == 0:
                            queue.append(r[0])
        judged = {last} | {trace[i] for i in range(W - 1) if trace[i + 1][0] in done}
        for s, a in trace:
            if (s, a) in judged:
                rows[s][1][a] += 1
