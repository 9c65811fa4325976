"""SSP (System Structure and Parameterization 1.0): a diagram out as one ``.ssp`` archive that other
co-simulation tools run (:func:`export_ssp`, :mod:`.write`), and their systems in as diagrams
(:func:`load_ssp`, :mod:`.read`). Parameter sets and mappings: :mod:`.parameters`; units: :mod:`.units`;
the SSP 1.0 schemas: :mod:`.schema`; the archive's file names: :mod:`.entries`; namespaces and the error:
:mod:`.common`."""

from .common import SspError
from .read import load_ssp
from .write import export_ssp

__all__ = ["SspError", "export_ssp", "load_ssp"]
