// The import check of a city scenario (`corridor check SCENARIO --figure FILE.png`, issue 13):
// the voxelized map seen from above, each column coloured by the height of its highest obstacle
// node above the column's terrain (buildings in a yellow-to-red ramp, other obstacles in green,
// bare ground in grey by terrain height), with the source's building outlines drawn over it in
// the same local frame, the no-fly polygons, start and goal. If the city came in right, the
// outlines sit on the coloured blocks; a shifted, mirrored or rotated import shows at a glance.
//
// Outlines: per solid, its GroundSurface polygons; a solid without ground semantics shows the
// outer rings of its non-vertical surfaces (roofs). Operating limits are not coloured (they are
// airspace, not matter): the polygons are drawn, the ceiling and floor are named in the title.
#pragma once

#include <string>

#include "corridor/core/result.h"
#include "corridor/pipeline/planning_session.h"

namespace corridor::report {

// Writes the PNG; an error when the scenario has no city map or the file cannot be written.
Status render_city_figure(const PlanningSession& session, const std::string& png_path);

}  // namespace corridor::report
