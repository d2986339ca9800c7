// Figures of a Monte Carlo simulation (PNG, drawn with Cairo and the report module's drawing
// helpers; the palette of corridor/report/figures.h). The same report gives the same bytes.
//
// Part of corridor::report, which sits above corridor::simulation: the simulation computes and
// serializes (JSON, Markdown), the report draws; the dependency goes one way.
#pragma once

#include <cstddef>
#include <string>

#include "corridor/core/result.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/simulation/simulation_report.h"

namespace corridor {

// Top view of each flight (plan, then baseline): obstacles, the predicted 2-sigma corridor of the
// joint model (filled) and of the paper model (dashed edges), the true paths of the sampled runs
// (red when they collided) and the nominal path coloured by navigation mode.
Status render_simulation_figure(const PlanningSession& session, const SimulationReport& report,
                                const std::string& png_path);

// Position error against time at the nodes of one flight: the RMS position error of the runs
// (sqrt of the trace of the second moment of e_X) and the position sigma sqrt(tr E_X) of each
// execution model; the 95 % band of the runs' value under the joint model shaded.
Status render_sigma_figure(const FlightReport& flight, const std::string& title, std::size_t runs,
                           const std::string& png_path);

// Writes STEM.json, STEM.md (linking the figure) and STEM.png: see report_files.
Result<ReportFiles> write_simulation_report(const PlanningSession& session,
                                            const SimulationReport& report,
                                            const std::string& output);

}  // namespace corridor
