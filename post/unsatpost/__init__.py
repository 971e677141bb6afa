"""Post-processing for LIGGGHTS-Unsat.

The physics lives in the C++ kernel (``src_ext/kernel/unsat_bridge.h``) and in the
LIGGGHTS output; this package reads, checks, tabulates and plots it.
"""
from .readers import MalformedFileError, Table, read_dump_custom, read_dump_local, read_table, read_thermo

__all__ = ["MalformedFileError", "Table", "read_dump_custom", "read_dump_local", "read_table", "read_thermo"]
__version__ = "0.1.0"
