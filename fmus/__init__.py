"""FMI interoperability: import any FMI 2.0/3.0 FMU as a block (:mod:`fmus.importer`); export symbolic
plants as FMUs (:mod:`fmus.export`); ``python -m fmus`` (:mod:`fmus.__main__`); a benchmark (:mod:`fmus.bench`)."""

from .export import FMUBuildError, export_fmu
from .importer import FmuBlock, FmuError

__all__ = ["FmuBlock", "FmuError", "FMUBuildError", "export_fmu"]
