"""Map the three source folders onto the one ``xol`` import package.

``reference/`` is ``xol``, ``sim/`` is ``xol.sim`` and ``conformance/`` is
``xol.conformance``; subpackages of each are found automatically, so adding a
folder with an ``__init__.py`` needs no edit here.

The data folders that the installed package reads at run time (the
conformance vectors, their schemas and the example adapters that ``xol demo``
runs) have no ``__init__.py``; they are declared here as namespace packages,
so that setuptools ships their files as package data (listed in
pyproject.toml) instead of warning that it would ignore them.  Committed
results (``sim/reproduce/example/``, ``sim/vision/*.md``, ``*.jsonl``) are not
package data: the docs read them from the repository.
"""

from setuptools import find_namespace_packages, find_packages, setup

ROOTS = {"xol": "reference", "xol.sim": "sim", "xol.conformance": "conformance"}

#: Data folders (no ``__init__.py``) of each root that the installed package needs.
DATA = {"xol.conformance": ["vectors", "schemas", "examples"]}

packages = []
for name, folder in ROOTS.items():
    packages.append(name)
    packages += [f"{name}.{sub}" for sub in find_packages(folder)]
    include = [pattern for top in DATA.get(name, []) for pattern in (top, f"{top}.*")]
    if include:
        found = find_namespace_packages(folder, include=include, exclude=["*__pycache__*"])
        packages += [f"{name}.{sub}" for sub in found if f"{name}.{sub}" not in packages]

setup(packages=packages, package_dir=ROOTS)
