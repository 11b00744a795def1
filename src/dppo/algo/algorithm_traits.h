// Every algorithm in one row: what the rest of dppo needs to know about it without building it.
// A new AlgorithmKind gets a row here (and a factory in make_algorithm.cc); without one,
// algorithm_traits throws instead of the algorithm silently taking another's settings.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "dppo/algo/algorithm_kind.h"
#include "dppo/algo/critic_config.h"

namespace dppo {

struct AlgorithmTraits {
  AlgorithmKind kind;
  // learns from a replay buffer with a squashed actor (sac.action_limit * tanh) and reads [sac]
  bool off_policy;
  std::optional<CriticKind> critic;  // the critic.kind it needs (none: either, PPO / DPPO)
  // the method's name in tables with an expected critic, and before "-<metric>" with quantiles
  const char* expected_name;
  const char* distributional_name;
};

inline constexpr AlgorithmTraits kAlgorithms[] = {
    {AlgorithmKind::kPpo, false, std::nullopt, "ppo", "dppo"},  // DPPO: critic.kind = quantile
    {AlgorithmKind::kSac, true, CriticKind::kExpected, "sac", "sac"},
    {AlgorithmKind::kDsac, true, CriticKind::kQuantile, "dsac", "dsac"},
};

inline const AlgorithmTraits& algorithm_traits(AlgorithmKind kind) {
  for (const auto& row : kAlgorithms) {
    if (row.kind == kind) return row;
  }
  throw std::logic_error("algorithm '" + std::string(kAlgorithmNames.name(kind)) +
                         "' has no row in algo/algorithm_traits.h");
}

}  // namespace dppo
