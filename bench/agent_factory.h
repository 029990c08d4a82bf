#pragma once
// Builds the agent a config names (PEARL, Stochastic PEARL) with its networks initialised from
// `rng`; a bad latent spec or agent name is an error naming the field.

#include <memory>

#include "agents/meta_agent.h"
#include "bench/config.h"

namespace ocean::bench {

std::unique_ptr<MetaAgent> make_agent(const Config& config, int obs_dim, int act_dim, Rng& rng);

}  // namespace ocean::bench
