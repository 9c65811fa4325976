"""Checks of what comes from outside the process, before it is used: each refuses in one line that names
the culprit, and none runs what it checks.

Archives (:mod:`.archive`: zip files confined to their folder, bounded, duplicate entries refused, every
reference resolved inside), XML (:mod:`.xml`: bounded, no document type, so no entities), the limits both
take (:mod:`.limits`), the temporary folders archives are unpacked into (:mod:`.scratch`: removed on every
exit Python sees, stale ones of dead processes removed) and how a culprit is shown in a message
(:mod:`.shown`). They use nothing but the standard library.
"""

__all__ = ["archive", "limits", "scratch", "shown", "xml"]
