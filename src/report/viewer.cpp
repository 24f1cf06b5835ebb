// report.html: the bundled template (generated report_template.cpp) and the run's data.
#include "ropenet/report/viewer.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "report/result_json.h"
#include "ropenet/assembly/instructions.h"

namespace ropenet {
namespace detail {
// Written by cmake/embed_file.cmake from the viewer's bundle (CMakeLists.txt, "report page").
extern const unsigned char kReportTemplateBytes[];
extern const std::size_t kReportTemplateSize;
}  // namespace detail

namespace {

using nlohmann::json;

// Seven significant digits: plenty for the page, and far shorter than a double's seventeen.
void round_floats(json& j) {
  if (j.is_number_float()) {
    const double x = j.get<double>();
    if (!std::isfinite(x)) return;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.7g", x);
    j = std::strtod(buf, nullptr);
  } else if (j.is_structured()) {
    for (auto& item : j) round_floats(item);
  }
}

// The surface in model units as flat arrays. Coordinates are rounded to a millionth of the
// object's largest side: k / 10^n is the double nearest to that decimal, so it prints short.
json surface_json(const TriMesh& unit_surface, const Frame& frame) {
  const double side = 1.0 / frame.scale;
  const double per = std::pow(10.0, 6 - std::floor(std::log10(side)));
  json positions = json::array();
  json indices = json::array();
  positions.get_ref<json::array_t&>().reserve(3 * unit_surface.num_vertices());
  indices.get_ref<json::array_t&>().reserve(3 * unit_surface.num_faces());
  for (int v = 0; v < unit_surface.num_vertices(); ++v) {
    const Vec3 p = frame.to_model(unit_surface.vertex(v));
    for (int k = 0; k < 3; ++k) positions.push_back(std::round(p[k] * per) / per);
  }
  for (int f = 0; f < unit_surface.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) indices.push_back(unit_surface.F(f, k));
  return {{"positions", std::move(positions)}, {"indices", std::move(indices)}};
}

json assembly_json(const AssemblyGuide& g, const std::vector<CircuitStep>& circuit) {
  json steps = json::array();
  for (size_t i = 0; i < g.steps.size(); ++i) {
    const AssemblyStep& s = g.steps[i];
    // The guide's steps are the circuit's, in order; `forward` tells which way an edge is walked.
    const bool forward = i < circuit.size() && circuit[i].edge == s.edge ? circuit[i].forward : true;
    steps.push_back({{"edge", s.edge},
                     {"from", s.from},
                     {"to", s.to},
                     {"forward", forward},
                     {"length_m", s.length_m},
                     {"turn", s.turn == Turn::kLeft ? "left" : "right"},
                     {"ties_knot", s.ties_knot},
                     {"last", s.last},
                     {"kind", s.kind}});
  }
  return {{"start_knot", g.start_knot},
          {"knots", g.knots},
          {"net_length_m", g.net_length_m},
          {"cut_length_m", g.cut_length_m},
          {"rope_diameter_m", g.rope_diameter_m},
          {"knot_allowance_diameters", kKnotAllowanceDiameters},
          {"end_allowance_m", kEndAllowanceM},
          {"steps", std::move(steps)}};
}

}  // namespace

std::string_view report_template() {
  return {reinterpret_cast<const char*>(detail::kReportTemplateBytes), detail::kReportTemplateSize};
}

std::string report_data_json(const RunResult& r) {
  json result = result_json(r);
  // Intermediate results (--keep-intermediate) are not drawn; they would only make the page big.
  result.erase("key_loops");
  result.erase("assistant_curves");
  if (result.contains("cross_field")) result["cross_field"].erase("singularities");
  round_floats(result);

  json data;
  data["format"] = "ropenet-report-1";
  data["result"] = std::move(result);
  data["surface"] = surface_json(r.intake.surface, r.intake.frame);
  json assembly = nullptr;
  if (r.assembly) {
    assembly = assembly_json(*r.assembly, r.net ? r.net->circuit : std::vector<CircuitStep>{});
    round_floats(assembly);
  }
  data["assembly"] = std::move(assembly);

  // '<' appears in JSON only inside strings, where \u003c means the same character.
  const std::string text = data.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + 64);
  for (char c : text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

std::string report_html(const RunResult& r) {
  const std::string_view page = report_template();
  const size_t at = page.find(kReportDataPlaceholder);
  if (at == std::string_view::npos || page.find(kReportDataPlaceholder, at + 1) != std::string_view::npos)
    throw std::logic_error("the report page template does not hold its data placeholder exactly once");
  std::string html;
  const std::string data = report_data_json(r);
  html.reserve(page.size() + data.size());
  html.append(page.substr(0, at));
  html.append(data);
  html.append(page.substr(at + kReportDataPlaceholder.size()));
  return html;
}

}  // namespace ropenet
