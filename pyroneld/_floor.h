/* _floor.h - the benchmark floor pass of pyroneld (see _floor.c). */
#ifndef PYRONELD_FLOOR_H
#define PYRONELD_FLOOR_H

#include "roneld.h"

/* Maximum of every element of the maps, read once in memory order. */
float pyroneld_floor_pass(const roneld_maps_t *maps);

#endif
