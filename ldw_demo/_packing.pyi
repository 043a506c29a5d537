"""Type stubs of the compiled extension ldw_demo._packing (see _packing.pyx)."""

from collections.abc import Sequence

from typing_extensions import disjoint_base

KIND_IDENTITY: int
KIND_LINEAR: int
INT_LIMIT: int

@disjoint_base
class FramePacker:
    def __init__(
        self,
        length: int,
        signals: Sequence[
            tuple[int, int, bool, int, float, float, float, float, int | None, dict[str, int]]
        ],
        counter: tuple[int, int],
        data_ids: Sequence[int],
        crc_table: Sequence[int],
        crc_start: int,
        crc_xor: int,
    ) -> None: ...
    def pack(self, values: tuple[float | int | str | None, ...], counter: int) -> bytes | None: ...
