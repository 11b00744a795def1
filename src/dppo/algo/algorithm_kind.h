// The algorithm of a run (the config's `algorithm` key); what the rest of dppo knows about each is
// its row in algorithm_traits.h.
#pragma once

#include "dppo/util/enum_names.h"

namespace dppo {

enum class AlgorithmKind { kPpo, kSac, kDsac };
inline constexpr EnumNames<AlgorithmKind, 3> kAlgorithmNames{
    {{{AlgorithmKind::kPpo, "ppo"}, {AlgorithmKind::kSac, "sac"}, {AlgorithmKind::kDsac, "dsac"}}}};

}  // namespace dppo
