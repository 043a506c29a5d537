"""Read the kernel's CAN receive lists and interface counters (guest side; parsing testable).

/proc/net/can/rcvlist_all lists, per device, the raw sockets whose filter passes every frame
(can_id 0 / mask 0: candump's and python-can's default). A receiver appears there once its
socket is bound, which is the moment it can no longer miss a frame (wait for it, or the
first frames are lost). Format (net/can/proc.c, can_rcvlist_proc_show): a header line per
receive list, then per entry "  device can_id can_mask function userdata matches ident".
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

RCVLIST_ALL = Path("/proc/net/can/rcvlist_all")

#: Columns of one entry line: device, can_id, can_mask, function, userdata, matches, ident.
_ENTRY_COLUMNS = 7


@dataclass(frozen=True)
class RcvEntry:
    """One receiver: device, filter id/mask (hex text as printed), frames matched, ident."""

    device: str
    can_id: str
    can_mask: str
    matches: int
    ident: str


def parse_rcvlist(text: str) -> list[RcvEntry]:
    """The entries of a /proc/net/can/rcvlist_* file; header and empty-list lines are skipped."""
    entries: list[RcvEntry] = []
    for line in text.splitlines():
        fields = line.split()
        if len(fields) != _ENTRY_COLUMNS or fields[0] == "device" or not fields[5].isdigit():
            continue
        device, can_id, can_mask, _func, _data, matches, ident = fields
        entries.append(RcvEntry(device, can_id, can_mask, int(matches), ident))
    return entries


def receivers_on(device: str, path: Path = RCVLIST_ALL) -> list[RcvEntry]:
    """The all-pass raw receivers bound to device now (empty when CAN is not loaded)."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        return []
    return [entry for entry in parse_rcvlist(text) if entry.device == device]


def interface_counter(device: str, counter: str, sys_root: Path = Path("/sys")) -> int:
    """A network interface statistic, e.g. tx_packets, from sysfs."""
    path = sys_root / "class" / "net" / device / "statistics" / counter
    return int(path.read_text().strip())
