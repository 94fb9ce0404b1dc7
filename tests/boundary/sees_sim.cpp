// Built with an on-board module's settings: must not compile.
#include "sim/plant.h"
