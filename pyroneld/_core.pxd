# _core.pxd - what the other extension modules of pyroneld (_stages, _bench) cimport from
# _core: the classes that hold libroneld's structs by value, the numpy maps as a strided
# roneld_maps_t, and the helpers every C call goes through. Cython shares them at import
# time through the module's C-API table, so one set of classes and checks serves every
# extension module.
# cython: language_level=3

from pyroneld._roneld cimport *


# A roneld_maps_t over a numpy array, holding a reference to the array.
cdef class _Maps:
    cdef roneld_maps_t m
    cdef object array
    cdef str layout


cdef class Lane:
    cdef roneld_lane_t _l
    cdef object _points
    cdef object _point_table(self)


cdef class Result:
    cdef roneld_result_t _r
    cdef object _left
    cdef object _right
    cdef object _all


cdef class _TrackerCore:
    cdef roneld_tracker_t _t
    cdef readonly object config
    # set while a call works on _t without the GIL; tested and set with the GIL
    # held, so a second thread's call sees it and raises instead of racing
    cdef bint _busy
    cdef int _enter(self, str what) except -1


# Raise the exception of a non-OK status; `what` is a key of pyroneld.messages.CONTEXTS and
# `numbers` its values (formatted only when st is an error).
cdef int _check(roneld_status_t st, str what, tuple numbers=*) except -1
# The same for a status of a C call on the maps of `mp` (pyroneld.maps_input words it).
cdef int _check_maps(roneld_status_t st, _Maps mp) except -1
# The maps argument as a checked roneld_maps_t over the array (copied only for bad strides).
cdef _Maps _make_maps(object maps, str layout)
# update()'s scale and offset into the descriptor's map-to-image fields (None: 1 and 0).
cdef int _map_to_image(roneld_maps_t *m, object scale, object offset) except -1
# A TrackerConfig (anything with as_dict()) as a checked roneld_config_t.
cdef int _config_from(object config, roneld_config_t *c) except -1
cdef Lane _lane_from(const roneld_lane_t *l)
