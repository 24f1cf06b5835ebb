// report.html from the C++ side: the template holds its placeholder once and refers to nothing
// outside the page; the page carries the run's data (model units), survives hostile text in
// it, and is written with the result folder when a net exists. What the page does in a
// browser is tested by report_page_test.mjs (ctest "report_page_browser").
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>

#include "report/great_circles.h"
#include "ropenet/assembly/instructions.h"
#include "ropenet/assembly/rope_circuit.h"
#include "ropenet/report/result_io.h"
#include "ropenet/report/viewer.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace ropenet {
namespace {

// The great circles with their circuit and assembly guide, as the assembly stage leaves them.
RunResult assembled_result() {
  RunResult r = testing::great_circle_result();
  const CircuitResult circuit = rope_circuit(*r.net);
  r.net->circuit = circuit.steps;
  r.assembly = make_assembly_guide(*r.net, circuit, 1.0 / r.intake.frame.scale, 0.01);
  r.completed.push_back(Stage::kAssembly);
  return r;
}

size_t count(const std::string_view text, const std::string_view what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string_view::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The JSON inside <script id="ropenet-data" ...>...</script>.
nlohmann::json inlined_data(const std::string& html) {
  const std::string open = "<script id=\"ropenet-data\" type=\"application/json\">";
  const size_t begin = html.find(open);
  EXPECT_NE(begin, std::string::npos);
  const size_t from = begin + open.size();
  const size_t end = html.find("</script>", from);
  EXPECT_NE(end, std::string::npos);
  return nlohmann::json::parse(html.substr(from, end - from));
}

TEST(ReportPage, TemplateHoldsThePlaceholderOnceAndTheWholeViewer) {
  const std::string_view page = report_template();
  EXPECT_EQ(count(page, kReportDataPlaceholder), 1u);
  EXPECT_EQ(page.substr(0, 15), "<!doctype html>");
  EXPECT_NE(page.find("id=\"step-label\""), std::string_view::npos);
  EXPECT_NE(page.find("SPDX-License-Identifier: MIT"), std::string_view::npos);  // three.js's notice
  EXPECT_GT(page.size(), 100000u);  // three.js is in it, not fetched
}

TEST(ReportPage, RefersToNothingOutsideThePage) {
  // No src or href attribute at all (so none to http:, https:, a protocol-relative address or a
  // file beside the page), no stylesheet, script, image or frame element that loads, no CSS
  // url() to an address or @import: every byte the page needs is in it. (Minified three.js has
  // "blendSrc=" and "toDataURL(": attributes are told apart by the space before them.)
  const std::string page(report_template());
  const std::regex attribute(R"([\s"'](src|href|srcset|action|poster)\s*=)", std::regex::icase);
  EXPECT_FALSE(std::regex_search(page, attribute));
  const std::regex address(R"((https?:)?//[a-z0-9.-]+\.[a-z]{2,}/)", std::regex::icase);
  std::smatch m;
  for (auto it = page.cbegin(); std::regex_search(it, page.cend(), m, address); it = m[0].second) {
    // Addresses may appear as text (three.js's comments name its site) but never as a reference.
    const std::string before(m[0].first - std::min<long>(12, m[0].first - page.cbegin()), m[0].first);
    EXPECT_EQ(before.find('='), std::string::npos) << "reference to " << m[0];
    EXPECT_EQ(before.find("url("), std::string::npos) << "reference to " << m[0];
  }
  for (const char* tag : {"<link", "<iframe", "<img", "<object", "<embed", "<base", "@import"})
    EXPECT_EQ(count(page, tag), 0u) << tag;
  EXPECT_EQ(count(page, "<script"), 2u);  // the data and the inlined viewer, neither with src
}

TEST(ReportPage, CarriesTheRunsDataInModelUnits) {
  const RunResult r = assembled_result();
  const std::string html = report_html(r);
  EXPECT_EQ(count(html, kReportDataPlaceholder), 0u);
  const auto data = inlined_data(html);
  EXPECT_EQ(data["format"], "ropenet-report-1");
  const auto& result = data["result"];
  EXPECT_EQ(result["format"], "ropenet-1");
  EXPECT_EQ(result["nodes"].size(), 2u);
  EXPECT_EQ(result["edges"].size(), 4u);
  EXPECT_EQ(result["circuit"].size(), 4u);
  // The north pole is at z = 1 on the shape (0 ≤ z ≤ 1), as in ropenet.json.
  EXPECT_NEAR(result["nodes"][0]["position"][2].get<double>(), 1.0, 1e-6);
  // The surface: every vertex and face, in model units (inside the shape's box).
  const auto& positions = data["surface"]["positions"];
  const auto& indices = data["surface"]["indices"];
  EXPECT_EQ(positions.size(), 3u * r.intake.surface.num_vertices());
  EXPECT_EQ(indices.size(), 3u * r.intake.surface.num_faces());
  for (size_t i = 2; i < positions.size(); i += 3) {
    EXPECT_GE(positions[i].get<double>(), -1e-6);
    EXPECT_LE(positions[i].get<double>(), 1.0 + 1e-6);
  }
  const Vec3 v0 = r.intake.frame.to_model(r.intake.surface.vertex(0));
  EXPECT_NEAR(positions[0].get<double>(), v0.x(), 1e-6);
  // The assembly: the start and one step per circuit edge, with the guide's lengths.
  const auto& assembly = data["assembly"];
  EXPECT_EQ(assembly["start_knot"], r.assembly->start_knot);
  ASSERT_EQ(assembly["steps"].size(), 4u);
  EXPECT_EQ(assembly["steps"][3]["last"], true);
  EXPECT_NEAR(assembly["steps"][0]["length_m"].get<double>(), r.assembly->steps[0].length_m, 1e-6);
  EXPECT_EQ(assembly["steps"][2]["forward"], r.net->circuit[2].forward);
  EXPECT_TRUE(assembly["steps"][0]["turn"] == "left" || assembly["steps"][0]["turn"] == "right");
  // Intermediate results stay out of the page.
  EXPECT_FALSE(result.contains("key_loops"));
  EXPECT_FALSE(result.contains("assistant_curves"));
}

TEST(ReportPage, WithoutAssemblyOrPlanThePageSaysSo) {
  RunResult r = testing::great_circle_result();  // tightened: no plan, no assembly
  r.net->circuit.clear();
  const auto data = inlined_data(report_html(r));
  EXPECT_TRUE(data["assembly"].is_null());
  EXPECT_FALSE(data["result"].contains("hoist"));
  EXPECT_EQ(data["result"]["edges"].size(), 4u);
}

TEST(ReportPage, TextInTheDataCannotEndTheScript) {
  RunResult r = assembled_result();
  r.input_path = "</script><script>alert(1)</script><!-- x";
  const std::string html = report_html(r);
  EXPECT_EQ(count(html, "</script"), 2u);  // the two script elements' own ends
  EXPECT_EQ(count(html, "<!--"), count(report_template(), "<!--"));
  EXPECT_EQ(inlined_data(html)["result"]["input"]["path"], r.input_path);  // unchanged once parsed
}

TEST(ReportPage, WrittenWithTheResultFolderWhenThereIsANet) {
  const RunResult r = assembled_result();
  const std::string dir = testing::scratch_dir("report") + "/result";
  write_result_folder(r, dir);
  ASSERT_TRUE(fs::exists(dir + "/report.html"));
  const std::string html = testing::read_file(dir + "/report.html");
  EXPECT_EQ(inlined_data(html)["result"]["nodes"].size(), 2u);

  RunResult no_net = r;
  no_net.net.reset();
  no_net.assembly.reset();
  const std::string dir2 = testing::scratch_dir("report") + "/intake-only";
  write_result_folder(no_net, dir2);
  EXPECT_TRUE(fs::exists(dir2 + "/ropenet.json"));
  EXPECT_FALSE(fs::exists(dir2 + "/report.html"));
}

}  // namespace
}  // namespace ropenet
