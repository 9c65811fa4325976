"""The thesis' laws and blocks, one package per chapter (``ch2``, ``ch3``, ``ch4``).

The robots they drive are in :mod:`blocks.robots`; the scenarios that wire them are in
:mod:`diagrams.scenarios.thesis`.
"""
