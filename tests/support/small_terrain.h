// A rough terrain small enough for a test: 3 levels x 8 columns, one column per type.
#pragma once

#include "dppo/tasks/locomotion/terrain.h"

namespace dppo {

inline TerrainConfig small_terrain() {
  TerrainConfig c;
  c.rows = 3, c.cols = 8;
  c.proportions = {1, 1, 1, 1, 1, 1, 1, 1};  // one column per type (8 shares: no flat)
  return c;
}

}  // namespace dppo
