// Built with an on-board module's settings: must not compile.
#include "scenes/renderer.h"
