"""The thesis' simulations, one module per chapter (``ch2``, ``ch3``, ``ch4``).

Importing this package imports every module in it, which registers their scenarios.
"""

import importlib
import pkgutil

for _mod in pkgutil.iter_modules(__path__):
    if not _mod.name.startswith("_"):
        importlib.import_module(f"{__name__}.{_mod.name}")
