"""Reproduce the paper's experiments on the soccer task (spec/reproduce.md).

The γ sweep, PAPS, PARP, Q-learning and random.

``xol reproduce --quick`` runs a small sweep in minutes; ``--full`` the
paper's settings (§4.1: 100 seeds; §4.2: γ every 0.1 from 0.5 to 1.0), on
a local process pool or on Ray (``--ray ADDRESS``).  Each job,
``(method, gamma, seed, config)``, is the pure function :func:`run_job`;
its result is a file of its own, written atomically, so a killed run
resumes where it stopped.  The summary CSV, the figures (Figs. 6-9, 16)
and ``report.md``, with a verdict on each claim of the paper, are
regenerated from those files.  ``xol reproduce --study NAME`` judges the
same claims under variants of the simulator and of the readings
(:mod:`~xol.sim.reproduce.study`).

>>> from xol.sim.reproduce import preset
>>> [job.name for job in preset("test").jobs()][:2]
['improved_parp-g0.8-s0000', 'paps-s0000']
"""

from .analysis import CLAIMS, collect, evaluate_claims
from .experiment import METHODS, PRESETS, Experiment, Job, JobConfig, departures, preset
from .jobs import run_job, streams
from .run import run_experiment, write_outputs
from .store import job_path, load_result, write_json_atomic
from .study import STUDIES, Study, Variant, study
from .study_run import run_study

__all__ = [
    "Job",
    "JobConfig",
    "Experiment",
    "PRESETS",
    "METHODS",
    "preset",
    "departures",
    "run_job",
    "streams",
    "run_experiment",
    "write_outputs",
    "collect",
    "evaluate_claims",
    "CLAIMS",
    "job_path",
    "load_result",
    "write_json_atomic",
    "STUDIES",
    "Study",
    "Variant",
    "study",
    "run_study",
]
