"""The runner's errors: a run list that cannot be run here (:class:`RunnerError`), a folder another
process holds (:class:`FolderBusy`), and the exit status of an interrupted run or study."""
from analysis.errors import InputError

#: Exit status of ``run`` and ``study`` interrupted by Ctrl-C (SIGINT): 128 + 2, the shell's.
EXIT_INTERRUPTED = 130


class RunnerError(InputError, RuntimeError):
    """The runs cannot be made as asked (YADE missing, a folder of other parameters, ...)."""


class FolderBusy(RunnerError):
    """Another process holds the folder's lock (analysis.run.lock.folder_lock)."""
