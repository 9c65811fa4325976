"""FMI interoperability: import any FMI 2.0/3.0 FMU as a block; export symbolic plants as FMUs."""

from .archive import FmuError
from .export import FMUBuildError, export_fmu
from .importer import FmuBlock

__all__ = ["FmuBlock", "FmuError", "FMUBuildError", "export_fmu"]
