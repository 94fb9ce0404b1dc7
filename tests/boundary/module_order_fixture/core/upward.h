// A module below sim that includes sim: boundary.module_order_catches_an_upward_include expects the scan to fail.
#include "sim/plant.h"
