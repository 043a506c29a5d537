"""Type stubs of the compiled extension ldw_demo._packing (see _packing.pyx)."""

from collections.abc import Callable, Sequence

import can
from typing_extensions import disjoint_base

from ldw_demo.codec import LaneValues, StatusValues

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

@disjoint_base
class CyclePacker:
    def __init__(
        self,
        ids: tuple[int, int, int],
        packers: tuple[FramePacker, FramePacker, FramePacker],
        tlc_limits: tuple[float, float],
        no_crossing: str,
        quality_unavailable: int,
        counters: dict[int, int],
        modulo: int,
        reference: Callable[[int, tuple[float | int | str | None, ...], int], bytes],
        message: Callable[..., can.Message],
    ) -> None: ...
    def frames(
        self, status: StatusValues, left: LaneValues, right: LaneValues
    ) -> tuple[can.Message, can.Message, can.Message]: ...
