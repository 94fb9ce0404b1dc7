// Including a module below is allowed.
#include "core/upward.h"
