"""The conformance suite: vectors, the adapter protocol and the runner.

Another implementation of xol, in any language, shows that it follows the
spec by passing these vectors (``spec/conformance.md``):

* :mod:`~xol.conformance.vectors` loads and checks the vector files under
  ``vectors/`` against ``schemas/``; :mod:`~xol.conformance.generate` and
  :mod:`~xol.conformance.learner_families` make the generated ones from the
  reference (``xol vectors generate``, :mod:`~xol.conformance.vectors_cli`);
* :mod:`~xol.conformance.protocol` carries JSON lines to a child process or
  an in-process adapter; :mod:`~xol.conformance.adapter` is the reference
  behind it, ``examples/xol_adapter.js`` an independent one;
* :mod:`~xol.conformance.runner` (``xol conform``) runs the vectors and
  :mod:`~xol.conformance.report` prints and writes the results.
"""
