// The one uniform draw the locomotion task's parts share.
#pragma once

#include <random>

#include "dppo/env/vec_env.h"

namespace dppo {

// A uniform draw from [low, high).
inline double uniform(Rng& rng, double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(rng);
}

}  // namespace dppo
