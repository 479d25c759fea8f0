"""Map the three source folders onto the one ``xol`` import package.

``reference/`` is ``xol``, ``sim/`` is ``xol.sim`` and ``conformance/`` is
``xol.conformance``; subpackages of each are found automatically, so adding a
folder with an ``__init__.py`` needs no edit here.
"""

from setuptools import find_packages, setup

ROOTS = {"xol": "reference", "xol.sim": "sim", "xol.conformance": "conformance"}

packages = []
for name, folder in ROOTS.items():
    packages.append(name)
    packages += [f"{name}.{sub}" for sub in find_packages(folder)]

setup(packages=packages, package_dir=ROOTS)
