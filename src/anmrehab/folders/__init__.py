"""Output folders: one rule for every command, so that nothing of a user's is ever lost.

Every command that writes a folder (``learn``, ``reproduce``, ``compare``, ``plan``,
``world``, ``trsp synth/cluster/match``) calls :func:`check_output` before it starts working,
and writes through this package:

1. **The path.** It must be able to be a folder (no part of it a file, no loop of links, names
   that fit the file system) that can be made and written; an empty name is refused. A folder
   made only for the check is removed again, so a refused command leaves nothing behind.
2. **Folders that are not a command's to fill** unless ``--force``: the current folder (``.``),
   the home folder, any folder above either (``..``, ``/``), and a folder holding the
   command's inputs.
3. **Whose files.** Each folder records what each command wrote in it (``.anmrehab.json``,
   :mod:`.ownership`). A folder holding anything the command did not write, hidden files
   (``.git``, ``.env``) included, is refused unless ``--force``. With ``--force`` only the
   command's own entries are ever replaced: a foreign file with a name the command writes
   stops it before any work, and foreign files are never moved or removed.
4. **One writer.** A lock (:mod:`.lock`) stops a second run on the same folder at once.
5. **Atomic writes.** A folder written whole (``plan``, ``world``, ``trsp``) is built aside
   and put in place at the end (:func:`replace_folder`): a failure leaves the folder as it
   was. A resumable run (``learn``, ``reproduce``, ``compare``) writes each file atomically
   and keeps a folder the same command resumes.

Who writes which names is :data:`OUTPUTS` (:mod:`.outputs`).
"""

from anmrehab.folders.check import check_output, check_resume, make_output
from anmrehab.folders.lock import release
from anmrehab.folders.outputs import OUTPUTS, RECORD, Output
from anmrehab.folders.ownership import contents, owner_of
from anmrehab.folders.paths import folder_error
from anmrehab.folders.write import note_written, replace_folder

__all__ = [
    "OUTPUTS",
    "RECORD",
    "Output",
    "check_output",
    "check_resume",
    "contents",
    "folder_error",
    "make_output",
    "note_written",
    "owner_of",
    "release",
    "replace_folder",
]
