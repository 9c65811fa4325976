"""Numerics the thesis' laws are built on: fractional integrals/derivatives (:mod:`.fractional`)
and the fuzzy gain scheduler (:mod:`.fuzzy`). Plain Python/numpy objects, not blocks."""
