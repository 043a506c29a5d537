/*
 * sizeof_probe.c - objects whose sizes footprint.py reads from the
 * cross-compiled object's symbol table (nm -S), so the budgets use the
 * target's own struct layout without running anything.
 */
#include "roneld.h"

roneld_tracker_t roneld_sizeof_tracker;
roneld_result_t roneld_sizeof_result;
roneld_config_t roneld_sizeof_config;
roneld_maps_t roneld_sizeof_maps;
