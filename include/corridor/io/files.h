// Moved to corridor/core/files.h (every module reads and writes files through it, so it sits at
// the bottom of the module order). This forwarding header keeps code written against the old
// path compiling; the include check (tests/layering) refuses it below `io`.
#pragma once

#include "corridor/core/files.h"
