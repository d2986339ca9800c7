// Moved to corridor/problem/city_map.h (a city map is part of the planning problem, which sits
// below the search). This forwarding header keeps code written against the old path compiling;
// the include check (tests/layering) refuses it below `io`.
#pragma once

#include "corridor/problem/city_map.h"
