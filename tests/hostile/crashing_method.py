"""A method that kills its own worker process on one clip (imported by spawned workers).

Used by test_eval_workers.py: a worker that dies by a signal breaks a
ProcessPoolExecutor, which is what a crash inside OpenCV or a C extension does.
"""

from __future__ import annotations

import os
import signal
from dataclasses import dataclass

from pyroneld.methods import MethodRunner, MethodSpec

#: The clip folder name on which the worker dies.
CRASH_CLIP = "crash"


class _CrashingRunner(MethodRunner):
    def lanes(self, item, detected=None):  # type: ignore[no-untyped-def]
        if item.frame.image_path.parent.name == CRASH_CLIP:
            os.kill(os.getpid(), signal.SIGKILL)
        return super().lanes(item, detected)


@dataclass(frozen=True)
class CrashingSpec(MethodSpec):
    """RONELDv2, except that the worker process dies on the clip named :data:`CRASH_CLIP`."""

    def make_runner(self) -> MethodRunner:
        return _CrashingRunner(self)
