"""Checks of what comes from outside the process, before it is used: each refuses in one line that names
the culprit, and none runs what it checks.

The trust model. A user's own blocks and FMUs run as native code by design: an FMU's binary is code the
user chose to run, a fused diagram's library is code this project generated from the user's equations.
What is *not* trusted is everything in between that someone else could have written or that a crash or a
full disk could have damaged:

* shared libraries, before any ``dlopen`` (:mod:`.elf`): an ELF for this interpreter's machine whose
  header tables and loaded segments lie inside the file, so that a cut or garbage file is refused instead
  of killing the process with SIGBUS;
* the disk cache (:mod:`.ownership` and :mod:`blocks.symbolic.disk_cache`): a folder or file another user
  can write is never read, nor written to;
* what the cache holds is parsed, never evaluated: sympy expressions by :mod:`.srepr` (sympy's
  constructors from an allow-list, literal arguments), C statements by :mod:`.c_lines` (the shape the
  printer writes, over known names), libraries by the hash in their manifest;
* FMU and SSP archives (:mod:`.archive`): zip files checked from their central directory, confined to
  their folder, bounded (:mod:`.limits`), duplicate entries refused, every reference resolved inside;
  their XML (:mod:`.xml`): bounded, UTF-8, no document type, so no entities; the temporary folders they
  are unpacked into (:mod:`.scratch`): removed on every exit Python sees, stale ones of dead processes
  removed; and how a culprit is quoted in a message (:mod:`.shown`).

``srepr`` needs sympy; the others use nothing but the standard library.
"""

__all__ = ["elf", "ownership", "srepr", "c_lines", "archive", "limits", "scratch", "shown", "xml"]
