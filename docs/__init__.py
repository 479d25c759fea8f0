"""The xol documentation site (Sphinx sources) and its browser check, ``python -m docs.check``."""
