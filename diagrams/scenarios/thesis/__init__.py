"""The thesis' simulations, one module per chapter (``ch2``, ``ch3``, ``ch4``); each registers its
scenarios when imported (:mod:`diagrams.scenarios.index` lists them)."""
