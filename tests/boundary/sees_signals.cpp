// Built with an on-board module's settings: the signals are visible.
#include "core/signals.h"
heli::NavEstimate probe_estimate;
