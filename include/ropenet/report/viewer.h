// The report page (DESIGN §3 "Report"): report.html, one self-contained page that opens offline
// from the file system. The page — three.js and viewer/src bundled by esbuild at build time —
// is compiled into the library as a template; report_html() inlines a run's data into it, so
// the page loads nothing else and the ropenet binary needs no files beside it.
#pragma once

#include <string>
#include <string_view>

#include "ropenet/pipeline.h"

namespace ropenet {

/// The text in the template that report_html() replaces with the run's data, inside
/// <script id="ropenet-data" type="application/json">.
constexpr std::string_view kReportDataPlaceholder = "/*ROPENET_DATA*/";

/// The bundled page template as built from viewer/ (holds kReportDataPlaceholder once).
std::string_view report_template();

/// The data the page shows, as JSON ("ropenet-report-1"): the run's ropenet.json document
/// (without the intermediate key loops and assistant curves), the surface as flat vertex and
/// index arrays, and the assembly steps; model units. Safe to inline in a <script> element:
/// every '<' is written as \u003c, so no "</script" or "<!--" can appear.
std::string report_data_json(const RunResult& result);

/// report.html of a run: the template with report_data_json() inlined.
std::string report_html(const RunResult& result);

}  // namespace ropenet
