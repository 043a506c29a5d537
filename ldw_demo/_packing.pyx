# _packing.pyx - the sender's per-cycle packing of one LDW message in C: each signal's value
# saturated and scaled to its raw number exactly as ldw_demo.codec.MessagePacker does it (the
# same IEEE double operations in the same order, Python's round-half-even), the raw numbers
# placed in their Intel (little-endian) bit fields, the E2E Profile 2 counter in its nibble and
# the CRC-8H2F over bytes 1.. and the data ID in byte 0, as ldw_demo.e2e.Protector gives it.
# The layout, ranges, value tables, data IDs and CRC table all come from the caller
# (ldw_demo.codec reads them from cantools' DBC once); anything outside the common case (NaN,
# a value of another type, a raw number outside its bit field) returns None, and the caller
# packs that frame with the Python reference, which raises the same errors it always did.
# cython: language_level=3

from libc.math cimport rint
from libc.stdint cimport int64_t, uint8_t, uint64_t

# Conversion kinds (cantools' IdentityConversion and LinearConversion of an integer signal).
KIND_IDENTITY = 0
KIND_LINEAR = 1
cdef enum:
    # A classic CAN frame carries at most 8 data bytes, so at most 64 one-bit signals.
    MAX_SIGNALS = 64
    MAX_BYTES = 8
    BYTE_BITS = 8
    # E2E Profile 2 (ldw_demo.e2e): the CRC in byte 0 over the bytes after it and the data
    # ID; the counter in the low nibble of byte 1 picks one of 16 data IDs; a byte-wise table.
    CRC_BYTE = 0
    COUNTER_BYTE = 1
    COUNTER_MASK = 0x0F
    DATA_IDS = 16
    CRC_TABLE_SIZE = 256
# Integers of unscaled signals are taken in C up to this magnitude (exact as doubles: 2^53);
# larger ones go to the Python reference.
INT_LIMIT = 2**53


cdef class FramePacker:
    """The bytes of one message from its signals' values (see the module comment).

    ``signals``: per signal, in the order :meth:`pack` takes the values, ``(start, length,
    signed, kind, scale, offset, lo, hi, not_available, choices)``: the Intel bit field (start
    bit, length), whether the raw number is two's complement, ``KIND_IDENTITY`` or
    ``KIND_LINEAR``, cantools' scale and offset, the physical range floats are saturated to
    and integers checked against (-inf / inf where the DBC gives none), the raw value sent for
    None (or None where the signal has no NotAvailable) and the value-table names -> raw
    numbers. ``counter``: the E2E counter's bit field (start, length), inside byte 1 (the
    CRC goes into byte 0, as Profile 2 lays them out); ``data_ids``: the 16 data IDs by
    counter; ``crc_table``: the CRC-8H2F register after each byte value (256 entries),
    ``crc_start`` and ``crc_xor`` its start and final XOR values.
    """

    cdef int n
    cdef int length
    cdef int start[MAX_SIGNALS]
    cdef int bits[MAX_SIGNALS]
    cdef bint signed[MAX_SIGNALS]
    cdef int kind[MAX_SIGNALS]
    cdef double scale[MAX_SIGNALS]
    cdef double offset[MAX_SIGNALS]
    cdef double lo[MAX_SIGNALS]
    cdef double hi[MAX_SIGNALS]
    cdef bint has_na[MAX_SIGNALS]
    cdef int64_t na_raw[MAX_SIGNALS]
    cdef list choices
    cdef int counter_start
    cdef int counter_bits
    cdef uint8_t data_ids[DATA_IDS]
    cdef uint8_t table[CRC_TABLE_SIZE]
    cdef uint8_t crc_start
    cdef uint8_t crc_xor

    def __init__(
        self,
        int length,
        signals,
        tuple counter,
        data_ids,
        crc_table,
        int crc_start,
        int crc_xor,
    ):
        cdef int k
        if not COUNTER_BYTE < length <= MAX_BYTES:
            raise ValueError(f"a message of {length} bytes is not packed here")
        if len(signals) > MAX_SIGNALS:
            raise ValueError(f"{len(signals)} signals: at most {MAX_SIGNALS}")
        if len(data_ids) != DATA_IDS or len(crc_table) != CRC_TABLE_SIZE:
            raise ValueError(f"{DATA_IDS} data IDs and a {CRC_TABLE_SIZE}-entry table needed")
        self.n = len(signals)
        self.length = length
        self.choices = []
        fields = [tuple(counter)]
        for k, spec in enumerate(signals):
            start, bits, signed, kind, scale, offset, lo, hi, na, names = spec
            if kind not in (KIND_IDENTITY, KIND_LINEAR):
                raise ValueError(f"signal {k}: unknown conversion kind {kind}")
            self.start[k] = start
            self.bits[k] = bits
            self.signed[k] = signed
            self.kind[k] = kind
            self.scale[k] = scale
            self.offset[k] = offset
            self.lo[k] = lo
            self.hi[k] = hi
            self.has_na[k] = na is not None
            self.na_raw[k] = 0 if na is None else na
            self.choices.append(dict(names))
            fields.append((start, bits))
        self.counter_start, self.counter_bits = counter
        if not (COUNTER_BYTE * BYTE_BITS <= self.counter_start
                and self.counter_start + self.counter_bits <= (COUNTER_BYTE + 1) * BYTE_BITS):
            raise ValueError(f"the counter's bit field {counter} is not inside byte 1")
        fields.append((CRC_BYTE * BYTE_BITS, BYTE_BITS))
        # the fields must not overlap and must lie inside the payload
        used = 0
        for start, bits in fields:
            if not (0 < bits < 64 and 0 <= start and start + bits <= length * BYTE_BITS):
                raise ValueError(f"bit field ({start}, {bits}) outside a {length}-byte payload")
            mask = ((1 << bits) - 1) << start
            if used & mask:
                raise ValueError(f"bit field ({start}, {bits}) overlaps another")
            used |= mask
        for k in range(DATA_IDS):
            self.data_ids[k] = data_ids[k]
        for k in range(CRC_TABLE_SIZE):
            self.table[k] = crc_table[k]
        self.crc_start = crc_start
        self.crc_xor = crc_xor

    cdef bint _place(self, uint64_t *word, int start, int bits, bint signed, double raw):
        """Put the integral ``raw`` into its bit field; False when it does not fit."""
        cdef double top = <double>(<int64_t>1 << (bits - 1 if signed else bits))
        cdef double bottom = -top if signed else 0.0
        if not (bottom <= raw < top):
            return False
        cdef int64_t value = <int64_t>raw
        cdef uint64_t mask = ((<uint64_t>1) << bits) - 1
        word[0] |= ((<uint64_t>value) & mask) << start
        return True

    def pack(self, tuple values, int counter):
        """The protected payload (bytes) of ``values`` (one per signal, see the class) with
        E2E counter ``counter``; None where the Python reference must pack it instead."""
        cdef uint64_t word = 0
        cdef int k
        cdef double d, raw
        cdef object v
        if len(values) != self.n:
            return None
        for k in range(self.n):
            v = values[k]
            if v is None:
                if not self.has_na[k]:
                    return None
                raw = <double>self.na_raw[k]
            elif type(v) is float:
                d = v
                if d != d:
                    return None
                # min(max(value, lo), hi), as Python's min and max pick
                if self.lo[k] > d:
                    d = self.lo[k]
                if self.hi[k] < d:
                    d = self.hi[k]
                if self.kind[k] == KIND_LINEAR:
                    d = (d - self.offset[k]) / self.scale[k]
                raw = rint(d)  # round-half-even, as Python's round()
            elif type(v) is int and self.kind[k] == KIND_IDENTITY:
                if not (-INT_LIMIT <= v <= INT_LIMIT and self.lo[k] <= v <= self.hi[k]):
                    return None
                raw = <double>(<int64_t>v)
            elif type(v) is str:
                found = (<dict>self.choices[k]).get(v)
                if found is None:
                    return None
                raw = <double>(<int64_t>found)
            else:
                return None
            if not self._place(&word, self.start[k], self.bits[k], self.signed[k], raw):
                return None
        if not self._place(&word, self.counter_start, self.counter_bits, False, <double>counter):
            return None
        cdef uint8_t payload[MAX_BYTES]
        for k in range(self.length):
            payload[k] = <uint8_t>((word >> (BYTE_BITS * k)) & 0xFF)
        # CRC-8H2F over the bytes after the CRC byte, then the data ID of the counter's value
        cdef uint8_t crc = self.crc_start
        for k in range(CRC_BYTE + 1, self.length):
            crc = self.table[crc ^ payload[k]]
        crc = self.table[crc ^ self.data_ids[payload[COUNTER_BYTE] & COUNTER_MASK]]
        payload[CRC_BYTE] = crc ^ self.crc_xor
        return (<char *>payload)[:self.length]


cdef class CyclePacker:
    """The three frames of one LDW cycle in one call: ``LDW_Status`` and the two lane
    messages, each exactly as :meth:`ldw_demo.codec.LdwCodec.status_frame` and
    :meth:`~ldw_demo.codec.LdwCodec.lane_frame` build it (the same Python operations on the
    values, in the same order: the unavailable side's estimates dropped, a TLC beyond its
    signal's last step sent as ``no_crossing``, a negative one as 0), with the next E2E counter
    of each message (``counters``, the codec's own dict, +1 per frame built) and its
    :class:`FramePacker`; a payload the packer hands back comes from ``reference(frame_id,
    values, counter)``, which raises where the codec always has. What it saves is the
    interpreter's steps between them: a cycle's frames are most of its Python.

    ``ids``: the frame ids of the status, left and right messages; ``packers``: their
    FramePackers (called through ``pack``, so a timing proxy of one will do, as
    tools/ldw/profile_cycle.py makes); ``tlc_limits``: the largest TLC (s) of TLCLeft and
    TLCRight sent as a number; ``message``: what makes a frame (``can.Message``).
    """

    cdef tuple ids
    cdef tuple packers
    cdef object tlc_left
    cdef object tlc_right
    cdef object no_crossing
    cdef int quality_unavailable
    cdef dict counters
    cdef int modulo
    cdef object reference
    cdef object message

    def __init__(self, tuple ids, tuple packers, tuple tlc_limits, no_crossing,
                 int quality_unavailable, dict counters, int modulo, reference, message):
        if len(ids) != 3 or len(packers) != 3 or len(tlc_limits) != 2:
            raise ValueError("three frame ids and packers, two TLC limits")
        if modulo < 1:
            raise ValueError("the counter modulo must be positive")
        self.ids = ids
        self.packers = packers
        self.tlc_left, self.tlc_right = tlc_limits
        self.no_crossing = no_crossing
        self.quality_unavailable = quality_unavailable
        self.counters = counters
        self.modulo = modulo
        self.reference = reference
        self.message = message

    cdef object _estimate(self, value, available):
        # ldw_demo.codec._estimate
        return float(value) if value is not None and available else None

    cdef object _tlc(self, tlc, limit):
        # LdwCodec._tlc: max(float(tlc), 0.0) keeps the first of equals, as max does
        if tlc is None or tlc > limit:
            return self.no_crossing
        d = float(tlc)
        return 0.0 if 0.0 > d else d

    cdef object _frame(self, int k, tuple values):
        # LdwCodec._frame
        frame_id = self.ids[k]
        counter = self.counters[frame_id]
        self.counters[frame_id] = (counter + 1) % self.modulo
        payload = self.packers[k].pack(values, counter)
        if payload is None:
            payload = self.reference(frame_id, values, counter)
        return self.message(arbitration_id=frame_id, data=payload, is_extended_id=False)

    cdef tuple _lane_values(self, v):
        # LdwCodec.lane_frame
        available = v.quality != self.quality_unavailable
        return (
            int(v.quality),
            int(v.seen),
            self._estimate(v.c0, available),
            self._estimate(v.c1, available),
            self._estimate(v.c2, available),
            self._estimate(v.view_range, available),
        )

    def frames(self, status, left, right):
        """The cycle's three frames (status, left, right) from a StatusValues and two
        LaneValues; each frame's counter is taken as it is built, as the codec's own calls
        one after the other do."""
        s_left = status.quality_left != self.quality_unavailable
        s_right = status.quality_right != self.quality_unavailable
        s_any = s_left or s_right
        values = (
            int(status.state),
            int(status.warning_left),
            int(status.warning_right),
            int(status.quality_left),
            int(status.quality_right),
            self._estimate(status.dlc_left, s_left),
            self._estimate(status.dlc_right, s_right),
            self._tlc(status.tlc_left, self.tlc_left) if s_left else None,
            self._tlc(status.tlc_right, self.tlc_right) if s_right else None,
            self._estimate(status.lateral_offset, s_any),
            self._estimate(status.lane_width, s_any),
        )
        first = self._frame(0, values)
        second = self._frame(1, self._lane_values(left))
        return first, second, self._frame(2, self._lane_values(right))
