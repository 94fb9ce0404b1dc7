// Built with an on-board module's settings: must not compile.
#include "core/truth.h"
heli::TruthState probe_truth;
