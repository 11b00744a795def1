// Every algorithm in one row: what the rest of dppo needs to know about it without building it.
// A new AlgorithmKind gets a row here (and a factory in make_algorithm.cc); without one,
// algorithm_traits throws instead of the algorithm silently taking another's settings.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "dppo/algo/ppo_config.h"
#include "dppo/algo/sac_config.h"

namespace dppo {

struct AlgorithmTraits {
  AlgorithmKind kind;
  // learns from a replay buffer with a squashed actor (sac.action_limit * tanh) and reads [sac]
  bool off_policy;
  std::optional<CriticKind> critic;  // the critic.kind it needs (none: either, PPO / DPPO)
};

inline constexpr AlgorithmTraits kAlgorithms[] = {
    {AlgorithmKind::kPpo, false, std::nullopt},  // PPO, or DPPO with critic.kind = quantile
    {AlgorithmKind::kSac, true, CriticKind::kExpected},
    {AlgorithmKind::kDsac, true, CriticKind::kQuantile},
};

inline const AlgorithmTraits& algorithm_traits(AlgorithmKind kind) {
  for (const auto& row : kAlgorithms) {
    if (row.kind == kind) return row;
  }
  throw std::logic_error("algorithm '" + std::string(kAlgorithmNames.name(kind)) +
                         "' has no row in algo/algorithm_traits.h");
}

}  // namespace dppo
