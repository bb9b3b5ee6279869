// The swarm's presets, which the API's evoreg_swarm_set_preset() applies.
#ifndef EVOREG_SWARM_H
#define EVOREG_SWARM_H

#include "../../include/evoreg.h"

namespace evoreg {

// Sets a swarm preset's coefficients; false if the preset is unknown.
bool swarm_apply_preset(evoreg_swarm_config *swarm, evoreg_swarm_preset preset);

}  // namespace evoreg

#endif
