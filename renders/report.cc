#include "renders/report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <unordered_map>

#include "analyzer/calibration.h"
#include "analyzer/error.h"
#include "analyzer/torque.h"
#include "renders/filmstrip.h"
#include "renders/html.h"
#include "renders/image.h"
#include "renders/views.h"
#include "validator/batch.h"

namespace graspscore {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

std::string Esc(std::string_view s) { return HtmlEscape(s); }

std::string Vec3Text(const Eigen::Vector3d& v, int digits = 3) {
  return "(" + FormatSig(v.x(), digits) + ", " + FormatSig(v.y(), digits) + ", " +
         FormatSig(v.z(), digits) + ")";
}

// Colours and marker shapes of rollout outcomes (Okabe–Ito, as the grasp classes).
std::string OutcomeColour(Outcome o) {
  switch (o) {
    case Outcome::kStable: return "#009E73";
    case Outcome::kRotated: return "#D55E00";
    case Outcome::kSlipped: return "#E69F00";
    case Outcome::kDropped: return "#000000";
    case Outcome::kInfeasible: return "#999999";
    case Outcome::kSimError: return "#CC79A7";
  }
  return "#999999";
}

std::string OutcomeShape(Outcome o) {
  switch (o) {
    case Outcome::kStable: return "circle";
    case Outcome::kRotated: return "square";
    default: return "cross";
  }
}

// A pale background for table cells of an outcome.
std::string OutcomeCellClass(Outcome o) { return std::string("o-") + OutcomeName(o); }

// Identifies a rollout: grasp, test and (slides) direction to 1e-6°.
std::string RolloutKey(const std::string& grasp_id, TestKind test, double direction_deg) {
  std::string k = grasp_id + '\x1f' + TestKindName(test);
  if (test == TestKind::kSlide) k += '\x1f' + std::to_string(std::llround(direction_deg * 1e6));
  return k;
}

const char* kCss = R"css(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; margin: 24px auto; max-width: 1320px;
       color: #222; line-height: 1.4; padding: 0 16px; }
h1 { font-size: 24px; margin-bottom: 4px; } h2 { font-size: 19px; margin-top: 32px;
  border-bottom: 1px solid #ccc; padding-bottom: 4px; } h3 { font-size: 15px; margin-bottom: 6px; }
.muted { color: #666; font-size: 13px; }
table { border-collapse: collapse; font-size: 13px; margin: 6px 0 12px 0; }
th, td { border: 1px solid #ccc; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #f0f0f0; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
table.sortable th { cursor: pointer; user-select: none; }
table.sortable th[data-dir="asc"]::after { content: " \25B2"; }
table.sortable th[data-dir="desc"]::after { content: " \25BC"; }
.kv th { width: 230px; }
.figures { display: flex; flex-wrap: wrap; gap: 16px; }
.figures figure { flex: 1 1 460px; max-width: 640px; }
figure { margin: 0; } figure img { display: block; border: 1px solid #ccc; width: 100%; height: auto; }
figcaption { font-size: 13px; color: #444; max-width: 640px; }
.swatch { display: inline-block; width: 14px; height: 14px; border-radius: 2px; vertical-align: -2px;
  margin-right: 5px; border: 1px solid #555; }
.legend span.item { margin-right: 16px; white-space: nowrap; }
.strip { display: flex; gap: 8px; flex-wrap: wrap; } .strip figure { flex: 1 1 300px; max-width: 420px; }
.confusion td, .confusion th { text-align: center; min-width: 70px; }
.cm-group { display: flex; flex-wrap: wrap; gap: 24px; }
.note { background: #fff8e0; border: 1px solid #e6d28a; padding: 6px 10px; font-size: 13px; }
.o-stable { background: #d9f2ea; } .o-rotated { background: #f8dccb; } .o-slipped { background: #fcecc8; }
.o-dropped { background: #d6d6d6; } .o-infeasible { background: #eeeeee; color: #666; }
.o-sim_error { background: #f3dcea; }
.scroll { max-height: 640px; overflow: auto; border: 1px solid #ddd; }
.scroll table { margin: 0; } .scroll th { position: sticky; top: 0; }
)css";

// Sorts the tables marked "sortable" by the clicked column: numerically for headers with
// data-num (cells' data-v, else their text; empty values last), else by text.
const char* kScript = R"js(
(function () {
  'use strict';
  function value(cell) {
    var v = cell.getAttribute('data-v');
    return v === null ? cell.textContent : v;
  }
  function number(s) {
    var f = parseFloat(s);
    return isNaN(f) ? Infinity : f;
  }
  var tables = document.querySelectorAll('table.sortable');
  Array.prototype.forEach.call(tables, function (table) {
    if (!table.tHead || !table.tBodies.length) return;
    var heads = table.tHead.rows[0].cells;
    Array.prototype.forEach.call(heads, function (th, col) {
      th.addEventListener('click', function () {
        var body = table.tBodies[0];
        var rows = Array.prototype.slice.call(body.rows);
        var asc = th.getAttribute('data-dir') !== 'asc';
        Array.prototype.forEach.call(heads, function (h) { h.removeAttribute('data-dir'); });
        th.setAttribute('data-dir', asc ? 'asc' : 'desc');
        var numeric = th.hasAttribute('data-num');
        rows.sort(function (a, b) {
          var x = value(a.cells[col]), y = value(b.cells[col]), c;
          if (numeric) {
            var fx = number(x), fy = number(y);
            c = fx === fy ? 0 : (fx < fy ? -1 : 1);
          } else {
            c = x.localeCompare(y);
          }
          return asc ? c : -c;
        });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
  });
  document.body.setAttribute('data-sortable-tables', String(tables.length));
})();
)js";

// A confusion matrix (ConfusionToJson form) as a table, stable = positive.
std::string ConfusionHtml(const nlohmann::json& c, const std::string& title) {
  const auto num = [&](const char* k) {
    return c.contains(k) && c[k].is_number() ? std::to_string(c[k].get<long long>()) : std::string("–");
  };
  const auto ratio = [&](const char* k) {
    return c.contains(k) && c[k].is_number() ? FormatFixed(c[k].get<double>(), 3) : std::string("–");
  };
  std::string h = "<div><h3>" + Esc(title) + "</h3><table class=\"confusion\">";
  h += "<tr><th></th><th>observed stable</th><th>observed unstable</th></tr>";
  h += "<tr><th>predicted stable</th><td>" + num("tp") + " <span class=\"muted\">TP</span></td><td>" +
       num("fp") + " <span class=\"muted\">FP</span>";
  if (c.contains("fp_slipped") && c["fp_slipped"].is_number() && c["fp_slipped"].get<long long>() > 0)
    h += "<br><span class=\"muted\">" + num("fp_slipped") + " slipped</span>";
  h += "</td></tr>";
  h += "<tr><th>predicted unstable</th><td>" + num("fn") + " <span class=\"muted\">FN</span></td><td>" +
       num("tn") + " <span class=\"muted\">TN</span></td></tr></table>";
  h += "<div class=\"muted\">n = " + num("n") + " · balanced accuracy " + ratio("balanced_accuracy") +
       " · precision (stable) " + ratio("precision_stable") + " · recall (stable) " +
       ratio("recall_stable") + "</div></div>";
  return h;
}

// Confusion matrices of an AgreementToJson document: all tests and each test with examples.
std::string AgreementHtml(const nlohmann::json& a, const std::string& what) {
  std::string h = "<div class=\"cm-group\">";
  for (const char* k : {"all", "lift", "hold", "slide"}) {
    if (!a.contains(k) || !a[k].is_object()) continue;
    const nlohmann::json& c = a[k];
    if (std::string(k) != "all" && c.value("n", 0) == 0) continue;
    h += ConfusionHtml(c, what + (std::string(k) == "all" ? ", all tests" : std::string(", ") + k));
  }
  h += "</div>";
  return h;
}

// A JSON value of a limits file as text: numbers to 4 significant digits, arrays in
// parentheses, null as "none".
std::string JsonText(const nlohmann::json& j) {
  if (j.is_null()) return "none";
  if (j.is_boolean()) return j.get<bool>() ? "yes" : "no";
  if (j.is_number()) return FormatSig(j.get<double>(), 4);
  if (j.is_string()) return j.get<std::string>();
  if (j.is_array()) {
    std::string s = "(";
    for (size_t i = 0; i < j.size(); ++i) s += (i ? ", " : "") + JsonText(j[i]);
    return s + ")";
  }
  std::string s;
  for (const auto& [k, v] : j.items()) s += (s.empty() ? "" : ", ") + k + ": " + JsonText(v);
  return s;
}

std::string Swatch(const std::string& colour) {
  return "<span class=\"swatch\" style=\"background:" + Esc(colour) + "\"></span>";
}

// One summary cell of a grasp's rollouts of a test.
struct TestCell {
  std::string html;
  std::string sort;
  std::string cls;
};

TestCell OutcomeCell(const std::vector<const RolloutRecord*>& recs) {
  if (recs.empty()) return {"", "", ""};
  if (recs.size() == 1) {
    const RolloutRecord& r = *recs.front();
    std::string text = OutcomeName(r.outcome);
    if (std::isfinite(r.max_rotation_rad))
      text += " <span class=\"muted\">" + FormatFixed(r.max_rotation_rad * kRadToDeg, 1) + "°</span>";
    return {text, std::to_string(static_cast<int>(r.outcome)), OutcomeCellClass(r.outcome)};
  }
  std::array<int, kNumOutcomes> counts{};
  for (const RolloutRecord* r : recs) ++counts[static_cast<size_t>(r->outcome)];
  std::string text;
  Outcome dominant = Outcome::kStable;
  int best = -1;
  for (int o = 0; o < kNumOutcomes; ++o) {
    if (counts[static_cast<size_t>(o)] == 0) continue;
    if (!text.empty()) text += " · ";
    text += std::to_string(counts[static_cast<size_t>(o)]) + " " + OutcomeName(static_cast<Outcome>(o));
    if (o != static_cast<int>(Outcome::kStable) && counts[static_cast<size_t>(o)] > best) {
      best = counts[static_cast<size_t>(o)];
      dominant = static_cast<Outcome>(o);
    }
  }
  const double stable_share =
      static_cast<double>(counts[static_cast<size_t>(Outcome::kStable)]) / static_cast<double>(recs.size());
  return {text, FormatFixed(1.0 - stable_share, 4),
          OutcomeCellClass(stable_share == 1.0 ? Outcome::kStable : dominant)};
}

struct Disagreement {
  const LabelledExample* example = nullptr;
  const RolloutRecord* record = nullptr;
  int grasp_index = -1;
  double margin = 0;
  bool predicted_stable = false;
};

}  // namespace

std::vector<RolloutRecord> RolloutRecords(const std::vector<RolloutResult>& results) {
  std::vector<RolloutRecord> records;
  records.reserve(results.size());
  for (const RolloutResult& r : results) {
    RolloutRecord rec;
    rec.grasp_id = r.grasp_id;
    rec.test = r.test.kind;
    rec.direction_deg = DirectionDeg(r.test).value_or(0.0);
    rec.outcome = r.outcome;
    rec.rotation_rad = r.rotation_rad;
    rec.max_rotation_rad = r.max_rotation_rad;
    rec.slip_m = r.slip_m;
    rec.line = static_cast<int>(records.size()) + 1;
    records.push_back(std::move(rec));
  }
  return records;
}

ReportSummary WriteReport(const ReportInput& input, const ReportOptions& options,
                          const std::string& out_dir, RenderContext* context) {
  const auto start = Clock::now();
  if (!input.analysis) throw InputError("report: no analysis given");
  const Analysis& analysis = *input.analysis;
  ReportSummary summary;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) ThrowInput(out_dir, "", "cannot create the report folder: " + ec.message());
  const std::filesystem::path dir(out_dir);
  summary.index_html = (dir / "index.html").string();

  const ObjectModel* object = input.object ? input.object : input.scene ? &input.scene->object : nullptr;
  Limits limits = LimitsOf(analysis.gripper);
  limits.model = analysis.model();
  const Eigen::Vector3d& tau_max = analysis.gripper.params.tau_max_Nm;
  const ValidatorParams protocol = input.validator ? *input.validator : ValidatorParams{};
  std::unordered_map<std::string, int> grasp_index;
  for (size_t i = 0; i < analysis.grasps.size(); ++i)
    grasp_index.emplace(analysis.grasps[i].grasp.id, static_cast<int>(i));

  // Rollouts: pairing with the analytic torques, per-grasp records, disagreements.
  std::optional<Pairing> pairing;
  std::unordered_map<std::string, const LabelledExample*> example_of;
  std::vector<std::array<std::vector<const RolloutRecord*>, kNumTestKinds>> records_of(
      analysis.grasps.size());
  std::vector<Disagreement> false_stable, false_unstable;
  if (input.rollouts) {
    pairing = PairRollouts(analysis, input.analysis_source.empty() ? "analysis" : input.analysis_source,
                           RolloutFile{*input.rollouts, {}},
                           input.rollouts_source.empty() ? "rollouts" : input.rollouts_source,
                           PairingOptions{});
    for (const LabelledExample& e : pairing->data.examples)
      example_of.emplace(RolloutKey(e.grasp_id, e.test, e.direction_deg), &e);
    for (const RolloutRecord& r : *input.rollouts) {
      const auto gi = grasp_index.find(r.grasp_id);
      if (gi == grasp_index.end()) continue;
      records_of[static_cast<size_t>(gi->second)][static_cast<size_t>(r.test)].push_back(&r);
      const auto ex = example_of.find(RolloutKey(r.grasp_id, r.test, r.direction_deg));
      if (ex == example_of.end()) continue;
      Disagreement d;
      d.example = ex->second;
      d.record = &r;
      d.grasp_index = gi->second;
      d.margin = ExampleMargin(*d.example, limits);
      d.predicted_stable = d.margin <= 1.0;
      if (d.predicted_stable && !d.example->stable) false_stable.push_back(d);
      if (!d.predicted_stable && d.example->stable) false_unstable.push_back(d);
    }
    // Most informative first: the most confident wrong predictions (ties by file order).
    std::stable_sort(false_stable.begin(), false_stable.end(),
                     [](const Disagreement& a, const Disagreement& b) { return a.margin < b.margin; });
    std::stable_sort(false_unstable.begin(), false_unstable.end(),
                     [](const Disagreement& a, const Disagreement& b) { return a.margin > b.margin; });
  }

  // Images.
  struct Figure {
    std::string file;
    std::string caption;  // HTML
  };
  std::vector<Figure> overview, torque_figures;
  struct StripHtml {
    std::string html;
  };
  std::vector<StripHtml> strips;
  const bool draw = options.images && input.scene;
  if (options.images && !input.scene)
    summary.notes.push_back("no compiled scene of the object: images and filmstrips are left out");
  std::unique_ptr<RenderContext> own_context;
  int renders_before = 0;
  double render_ms_before = 0;
  double filmstrip_ms = 0, filmstrip_render_ms = 0;
  if (draw) {
    if (!context) {
      own_context = std::make_unique<RenderContext>(options.render);
      context = own_context.get();
    }
    renders_before = context->render_count();
    render_ms_before = context->render_ms();
    const Scene& scene = *input.scene;
    const RenderSettings& rs = context->settings();
    const std::vector<int> shown = SelectGlyphGrasps(analysis, options.max_glyphs);
    const std::string shown_text =
        shown.size() == analysis.grasps.size()
            ? "all " + std::to_string(shown.size()) + " grasps"
            : std::to_string(shown.size()) + " of " + std::to_string(analysis.grasps.size()) +
                  " grasps (every recommended one and an even sample of each class)";
    const auto save = [&](const std::string& name, const Image& im) {
      const std::string path = (dir / name).string();
      WritePng(path, im);
      summary.images.push_back(path);
      return name;
    };
    const FreeCamera top = TopCamera(scene, analysis, shown, rs);
    const FreeCamera oblique = ObliqueCamera(scene, analysis, shown, rs);
    overview.push_back(
        {save("overview_top.png", RenderGraspView(*context, scene, analysis, shown, GlyphColouring::kClass, top)),
         "Top view: " + shown_text + " drawn as gripper outlines at their poses (fingers, base, "
         "approach stem), coloured by class."});
    overview.push_back(
        {save("overview_oblique.png",
              RenderGraspView(*context, scene, analysis, shown, GlyphColouring::kClass, oblique)),
         "Oblique view of the same grasps."});
    torque_figures.push_back(
        {save("torque_lift.png",
              RenderGraspView(*context, scene, analysis, shown, GlyphColouring::kLiftTorque, top)),
         "Lift torque: colour = (|τx|/τmax,x, |τy|/τmax,y, |τz|/τmax,z) as (R, G, B), clipped at "
         "1. Black: little torque; a saturated channel: that axis at or over its limit."});
    torque_figures.push_back(
        {save("torque_slide.png",
              RenderGraspView(*context, scene, analysis, shown, GlyphColouring::kSlideTorque, top)),
         "Slide torque at each grasp's worst direction, coloured the same way."});

    // Filmstrips of the most informative disagreements, alternating the two kinds.
    const auto film_start = Clock::now();
    const double film_render_before = context->render_ms();
    std::vector<const Disagreement*> chosen;
    std::set<int> grasps_used;
    size_t a = 0, b = 0;
    while (static_cast<int>(chosen.size()) < options.filmstrips &&
           (a < false_stable.size() || b < false_unstable.size())) {
      const bool take_a = a < false_stable.size() && (chosen.size() % 2 == 0 || b >= false_unstable.size());
      const Disagreement* d = take_a ? &false_stable[a++] : &false_unstable[b++];
      if (grasps_used.count(d->grasp_index)) continue;
      grasps_used.insert(d->grasp_index);
      chosen.push_back(d);
    }
    for (size_t k = 0; k < chosen.size(); ++k) {
      const Disagreement& d = *chosen[k];
      const GraspAnalysis& ga = analysis.grasps[static_cast<size_t>(d.grasp_index)];
      FilmstripOptions fo;
      fo.seed = input.seed;
      const Filmstrip film =
          RenderFilmstrip(*context, scene, protocol, ga.grasp, d.record->test, d.record->direction_deg, fo);
      std::string test_text = TestKindName(d.record->test);
      if (d.record->test == TestKind::kSlide)
        test_text += " at θ = " + FormatSig(d.record->direction_deg, 4) + "°";
      std::string h = "<h3>" + std::to_string(k + 1) + ". grasp " + Esc(ga.grasp.id) + ", " +
                      Esc(test_text) + ": analysis says " +
                      (d.predicted_stable ? "stable" : "unstable") + " (margin " +
                      FormatSig(d.margin, 3) + "), rollout " + OutcomeName(d.record->outcome) +
                      "</h3>\n";
      if (!film.feasible) {
        h += "<p class=\"note\">The grasp could not be replayed: " + Esc(film.result.reason) + "</p>";
      } else {
        if (film.result.outcome != d.record->outcome)
          h += "<p class=\"note\">The replay ended " + std::string(OutcomeName(film.result.outcome)) +
               ", not " + OutcomeName(d.record->outcome) +
               " as recorded: the rollouts were made with other scene or protocol settings.</p>";
        h += "<div class=\"strip\">";
        for (size_t f = 0; f < film.frames.size(); ++f) {
          const FilmstripFrame& fr = film.frames[f];
          const std::string name = "film_" + std::to_string(k + 1) + "_" + std::to_string(f + 1) + ".png";
          save(name, fr.image);
          h += "<figure><img src=\"" + name + "\" alt=\"" + Esc(fr.label) + "\" width=\"420\"><figcaption>" +
               Esc(fr.label) + ", t = " + FormatFixed(fr.test_time_s, 2) + " s, ΔR = " +
               FormatFixed(fr.rotation_rad * kRadToDeg, 1) + "°</figcaption></figure>";
        }
        h += "</div><p class=\"muted\">Replayed: " + std::string(OutcomeName(film.result.outcome)) +
             (film.result.decided_at_s >= 0 ? " at t = " + FormatFixed(film.result.decided_at_s, 2) + " s" : "") +
             "; played out to the end of the test: max ΔR " +
             FormatFixed(film.played.max_rotation_rad * kRadToDeg, 1) + "°, slip " +
             FormatFixed(film.played.slip_m * 1000, 1) + " mm, ended " + OutcomeName(film.played.outcome) +
             ". τ_G = " + Vec3Text(d.example->tau_G) + " N·m against τmax = " + Vec3Text(tau_max) +
             " N·m.</p>";
      }
      strips.push_back({h});
    }
    filmstrip_render_ms = context->render_ms() - film_render_before;
    filmstrip_ms = MsSince(film_start);
  }

  // ---- The page.
  const std::string object_name = analysis.object_name.empty() ? "(unnamed object)" : analysis.object_name;
  const std::string title = options.title.empty() ? "graspscore report: " + object_name : options.title;
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  h += "<link rel=\"icon\" href=\"data:,\">\n";
  h += "<title>" + Esc(title) + "</title>\n<style>" + kCss + "</style>\n</head>\n<body>\n";
  h += "<h1>" + Esc(title) + "</h1>\n<div class=\"muted\">";
  h += "analysis: " + Esc(input.analysis_source.empty() ? "(in memory)" : input.analysis_source);
  if (input.rollouts)
    h += " · rollouts: " + Esc(input.rollouts_source.empty() ? "(in memory)" : input.rollouts_source);
  if (input.limits)
    h += " · limits: " + Esc(input.limits_source.empty() ? "(in memory)" : input.limits_source);
  h += "</div>\n";
  for (const std::string& n : summary.notes) h += "<p class=\"note\">" + Esc(n) + "</p>\n";

  // Object and gripper (placed after the pictures).
  std::string about;
  about += "<h2>Object</h2>\n<table class=\"kv\">";
  about += "<tr><th>name</th><td>" + Esc(object_name) + "</td></tr>";
  about += "<tr><th>mass</th><td>" + FormatSig(analysis.mass_kg, 4) + " kg</td></tr>";
  about += "<tr><th>centre of mass (object frame)</th><td>" + Vec3Text(analysis.com_O, 4) + " m</td></tr>";
  about += "<tr><th>resting pose: origin in the world</th><td>" + Vec3Text(analysis.X_WO.translation(), 4) +
       " m</td></tr>";
  if (object && !object->source.empty())
    about += "<tr><th>source</th><td>" + Esc(object->source) + "</td></tr>";
  if (object) about += "<tr><th>friction (pads)</th><td>" + FormatSig(object->friction, 3) + "</td></tr>";
  about += "<tr><th>table friction μ_t</th><td>" + FormatSig(analysis.options.table_friction, 3) + "</td></tr>";
  about += "</table>\n";
  if (object) {
    about += "<table><tr><th>part</th><th>shape</th><th>size [m]</th><th>position in O [m]</th>"
         "<th>mass [kg]</th></tr>";
    for (const Part& p : object->parts) {
      about += "<tr><td>" + Esc(p.name.empty() ? "(unnamed)" : p.name) + "</td><td>" + ShapeName(p.shape) +
           (p.shape == Shape::kMesh ? " (" + std::to_string(p.mesh.vertices.size()) + " vertices)" : "") +
           "</td><td>" + (p.shape == Shape::kMesh ? "" : Vec3Text(p.size_m)) + "</td><td>" +
           Vec3Text(p.X_OP.translation()) + "</td><td class=\"num\">" +
           FormatSig(p.props_O.mass_kg, 3) + "</td></tr>";
    }
    about += "</table>\n";
  } else {
    about += "<p class=\"muted\">Parts are not shown: the report was made from the analysis alone.</p>\n";
  }

  // Gripper.
  const GripperSpec& gs = analysis.gripper;
  about += "<h2>Gripper</h2>\n<table class=\"kv\">";
  about += "<tr><th>name</th><td>" + Esc(gs.name) + "</td></tr>";
  about += "<tr><th>max opening</th><td>" + FormatSig(gs.max_opening_m, 3) + " m</td></tr>";
  about += "<tr><th>grip force</th><td>" + FormatSig(gs.grip_force_N, 4) + " N</td></tr>";
  about += "<tr><th>torque model</th><td>" + std::string(TorqueModelName(limits.model)) + "</td></tr>";
  if (limits.model == TorqueModel::kContact)
    about += "<tr><th>contact levers c (x, y, z)</th><td>" + Vec3Text(gs.params.contact_lever_m, 4) +
             " m: limits F·(c_x + μw), F·μ·c_y, F·(c_z + μw)</td></tr>";
  else
    about += "<tr><th>τmax (x approach, y closing, z)</th><td>" + Vec3Text(tau_max, 4) + " N·m</td></tr>";
  about += "<tr><th>source of the limits</th><td>" + Esc(gs.tau_max_source) + "</td></tr>";
  about += "<tr><th>recommendation</th><td>margin ≤ " + FormatSig(gs.ranking.margin_threshold, 3) +
       ", at most " + std::to_string(gs.ranking.recommended_count) + " per test</td></tr>";
  about += "<tr><th>clustering</th><td>centres within " + FormatSig(gs.clustering.position_threshold_m, 3) +
       " m and orientations within " + FormatSig(gs.clustering.angle_threshold_rad * kRadToDeg, 3) +
       "°</td></tr>";
  about += "</table>\n";

  // Classes.
  std::array<int, kNumGraspClasses> class_count{};
  int rec_lift = 0, rec_slide = 0;
  for (const GraspAnalysis& g : analysis.grasps) {
    ++class_count[static_cast<size_t>(ClassOf(g))];
    rec_lift += g.recommended_lift;
    rec_slide += g.recommended_slide;
  }
  std::vector<std::string> notes = input.notes;
  if (analysis.settle && !analysis.settle->ok()) {
    const std::string m = analysis.settle->Message(analysis.object_name);
    if (std::find(notes.begin(), notes.end(), m) == notes.end()) notes.insert(notes.begin(), m);
  }
  if (!notes.empty()) {
    h += "<div class=\"note\"><ul>";
    for (const std::string& n : notes) h += "<li>" + Esc(n) + "</li>";
    h += "</ul></div>\n";
  }
  h += "<h2>Grasps at a glance</h2>\n<p>" + std::to_string(analysis.grasps.size()) + " grasps in " +
       std::to_string(analysis.options.slide_directions) + " slide directions; " +
       std::to_string(rec_lift) + " recommended for lifting, " + std::to_string(rec_slide) +
       " for sliding.</p>\n<p class=\"legend\">";
  for (int c = 0; c < kNumGraspClasses; ++c) {
    const auto gc = static_cast<GraspClass>(c);
    h += "<span class=\"item\">" + Swatch(HexColour(GraspClassColour(gc))) + "stable for " +
         std::string(GraspClassLabel(gc)) + ": " + std::to_string(class_count[static_cast<size_t>(c)]) +
         "</span>";
  }
  h += "</p>\n<p class=\"muted\">Palette: Okabe–Ito colours, distinguishable with the common colour "
       "vision deficiencies; glyphs of grasps stable for neither test are also drawn thinner.</p>\n";
  if (!overview.empty()) {
    h += "<div class=\"figures\">";
    for (const Figure& f : overview)
      h += "<figure><img src=\"" + f.file + "\" alt=\"grasps coloured by class\" width=\"" +
           std::to_string(options.render.width_px) + "\"><figcaption>" + f.caption +
           "</figcaption></figure>";
    h += "</div>\n";
  }
  if (!torque_figures.empty()) {
    h += "<h2>Torques in the gripper frame</h2>\n<p class=\"legend\">"
         "<span class=\"item\">" + Swatch("#ff0000") + "|τx| (about the approach axis)</span>"
         "<span class=\"item\">" + Swatch("#00ff00") + "|τy| (about the closing axis)</span>"
         "<span class=\"item\">" + Swatch("#0000ff") + "|τz|</span>"
         "<span class=\"item\">" + Swatch("#000000") + "none</span>"
         "<span class=\"item\">" + Swatch("#ffffff") + "all axes at their limits</span></p>\n"
         "<div class=\"figures\">";
    for (const Figure& f : torque_figures)
      h += "<figure><img src=\"" + f.file + "\" alt=\"grasps coloured by torque\" width=\"" +
           std::to_string(options.render.width_px) + "\"><figcaption>" + f.caption +
           "</figcaption></figure>";
    h += "</div>\n";
  }

  h += about;

  // Rollouts and agreement.
  if (pairing) {
    h += "<h2>Rollouts and agreement</h2>\n";
    h += "<table><tr><th>test</th>";
    for (int o = 0; o < kNumOutcomes; ++o) h += "<th>" + std::string(OutcomeName(static_cast<Outcome>(o))) + "</th>";
    h += "</tr>";
    for (int t = 0; t < kNumTestKinds; ++t) {
      int n = 0;
      for (int o = 0; o < kNumOutcomes; ++o) n += pairing->outcomes[static_cast<size_t>(t)][static_cast<size_t>(o)];
      if (n == 0) continue;
      h += "<tr><th>" + std::string(TestKindName(static_cast<TestKind>(t))) + "</th>";
      for (int o = 0; o < kNumOutcomes; ++o)
        h += "<td class=\"num\">" + std::to_string(pairing->outcomes[static_cast<size_t>(t)][static_cast<size_t>(o)]) + "</td>";
      h += "</tr>";
    }
    h += "</table>\n<p class=\"muted\">Labels: stable → stable; rotated, dropped and slipped → "
         "unstable; infeasible and sim_error are left out (" + std::to_string(pairing->excluded) +
         " rollouts). Each slide rollout is compared with the analytic torque at its own "
         "direction; hold uses the lift torque.</p>\n";
    if (pairing->data.examples.empty()) {
      h += "<p class=\"note\">No rollout could be labelled.</p>\n";
    } else {
      h += AgreementHtml(AgreementToJson(Agreement(pairing->data.examples, limits)),
                         std::string("the analysis' ") + TorqueModelName(limits.model) + " model");
      if (input.limits) {
        try {
          GripperSpec fitted_spec = analysis.gripper;
          ApplyLimitsJson(*input.limits, input.limits_source, fitted_spec);
          Limits fitted = LimitsOf(fitted_spec);
          h += "<p>With the calibrated limits (" + std::string(TorqueModelName(fitted.model)) + " model):</p>" +
               AgreementHtml(AgreementToJson(Agreement(pairing->data.examples, fitted)), "calibrated limits");
        } catch (const InputError& e) {
          h += "<p class=\"note\">" + Esc(e.what()) + "</p>";
        }
      }
      // Scatter plots: margin at the rollout's direction against the measured max rotation.
      const double rotated_deg = protocol.rotated_rad * kRadToDeg;
      for (int pass = 0; pass < 2; ++pass) {
        ScatterPlot plot;
        plot.title = pass == 0 ? "Lift and hold: margin vs. measured rotation"
                               : "Slide: margin at the rollout's direction vs. rotation";
        plot.x_label = "margin (≤ 1: predicted stable)";
        plot.y_label = "max ΔR of the object in the hand [°]";
        plot.x_rules = {1.0};
        plot.y_rules = {rotated_deg};
        plot.y_max = 0;
        double lo = 1e300, hi = 0, top = 0;
        for (const RolloutRecord& r : *input.rollouts) {
          if ((r.test == TestKind::kSlide) != (pass == 1)) continue;
          const auto ex = example_of.find(RolloutKey(r.grasp_id, r.test, r.direction_deg));
          if (ex == example_of.end() || !std::isfinite(r.max_rotation_rad)) continue;
          ScatterPoint p;
          p.x = ExampleMargin(*ex->second, limits);
          p.y = r.max_rotation_rad * kRadToDeg;
          p.colour = OutcomeColour(r.outcome);
          p.shape = OutcomeShape(r.outcome);
          p.tooltip = r.grasp_id + " · " + TestKindName(r.test) +
                      (r.test == TestKind::kSlide ? " θ=" + FormatSig(r.direction_deg, 4) + "°" : "") +
                      " · " + OutcomeName(r.outcome) + " · margin " + FormatSig(p.x, 3) + " · ΔR " +
                      FormatFixed(p.y, 1) + "°";
          if (p.x > 0) lo = std::min(lo, p.x);
          hi = std::max(hi, p.x);
          top = std::max(top, p.y);
          plot.points.push_back(std::move(p));
        }
        if (plot.points.empty()) continue;
        plot.log_x = lo < 1e300 && hi / lo > 50;
        plot.y_max = std::min(std::max(top, 2 * rotated_deg), 90.0);
        for (Outcome o : {Outcome::kStable, Outcome::kRotated, Outcome::kSlipped, Outcome::kDropped})
          plot.legend.push_back({OutcomeName(o), OutcomeColour(o), OutcomeShape(o)});
        h += ScatterSvg(plot);
      }
      h += "<p class=\"muted\">Dashed lines: margin 1 (the analysis' stability limit) and the "
           "rotation threshold of the protocol (" + FormatFixed(rotated_deg, 1) +
           "°). Points right of the vertical line and below the horizontal one are grasps the "
           "analysis rejects that held; points left of it and above are grasps it accepts that "
           "turned. Triangles at the top are clipped. Hover a point for its grasp.</p>\n";
    }
  }

  // Calibration.
  if (input.limits) {
    const nlohmann::json& L = *input.limits;
    h += "<h2>Calibration</h2>\n<table class=\"kv\">";
    if (L.contains("model") && L["model"].is_string())
      h += "<tr><th>model</th><td>" + Esc(L["model"].get<std::string>()) + "</td></tr>";
    if (L.contains("tau_max_Nm") && L["tau_max_Nm"].is_array())
      h += "<tr><th>τmax</th><td>" + Esc(JsonText(L["tau_max_Nm"])) + " N·m</td></tr>";
    if (L.value("model", std::string()) == "contact" && L.contains("contact_lever_m"))
      h += "<tr><th>contact levers c</th><td>" + Esc(JsonText(L["contact_lever_m"])) + " m</td></tr>";
    if (L.contains("wedge_factor") && L.value("model", std::string()) != "thesis")
      h += "<tr><th>slide model</th><td>wedge factor " + Esc(JsonText(L["wedge_factor"])) + ", jam amplification " +
           Esc(JsonText(L.value("jam_amplification", nlohmann::json()))) + "</td></tr>";
    if (L.contains("margin_threshold") && L["margin_threshold"].is_number())
      h += "<tr><th>fitted margin threshold</th><td>" + FormatSig(L["margin_threshold"].get<double>(), 4) + "</td></tr>";
    if (L.contains("source") && L["source"].is_string())
      h += "<tr><th>source</th><td>" + Esc(L["source"].get<std::string>()) + "</td></tr>";
    const nlohmann::json* F = L.contains("fitted") && L["fitted"].is_object() ? &L["fitted"] : nullptr;
    if (F) {
      const nlohmann::json& f = *F;
      if (f.contains("prior") && f["prior"].is_object() && f["prior"].contains("tau_max_Nm"))
        h += "<tr><th>prior τmax</th><td>" + Esc(JsonText(f["prior"]["tau_max_Nm"])) + " N·m, margin " +
             Esc(JsonText(f["prior"].value("margin_threshold", nlohmann::json()))) + "</td></tr>";
      if (f.contains("n_examples")) h += "<tr><th>examples</th><td>" + Esc(JsonText(f["n_examples"])) + "</td></tr>";
      if (f.contains("n_objects")) h += "<tr><th>objects</th><td>" + Esc(JsonText(f["n_objects"])) + "</td></tr>";
      if (f.contains("folds")) h += "<tr><th>folds (by object)</th><td>" + Esc(JsonText(f["folds"])) + "</td></tr>";
      if (f.contains("objective") && f["objective"].is_string())
        h += "<tr><th>objective (τmax)</th><td>" + Esc(f["objective"].get<std::string>()) + "</td></tr>";
      if (f.contains("margin_objective") && f["margin_objective"].is_string())
        h += "<tr><th>objective (margin)</th><td>" + Esc(f["margin_objective"].get<std::string>()) + "</td></tr>";
    }
    h += "</table>\n";
    if (F) {
      const nlohmann::json& f = *F;
      if (L.contains("fit") && L["fit"].is_object() && L["fit"].contains("axes") && L["fit"]["axes"].is_array()) {
        h += "<table><tr><th>parameter</th><th>value</th><th>prior</th><th>identified</th><th>interval</th>"
             "<th>evidence below / above</th><th>why</th></tr>";
        std::vector<nlohmann::json> rows(L["fit"]["axes"].begin(), L["fit"]["axes"].end());
        for (const char* name : {"wedge_factor", "jam_amplification"})
          if (L["fit"].contains(name)) {
            nlohmann::json w = L["fit"][name];
            w["parameter"] = name;
            rows.push_back(w);
          }
        for (const nlohmann::json& a : rows) {
          if (!a.is_object()) continue;
          const bool identified = a.value("identified", false);
          h += "<tr><td>" + Esc(a.value("parameter", std::string("?"))) +
               (a.contains("axis") ? "[" + Esc(a.value("axis", std::string())) + "]" : std::string()) +
               "</td><td class=\"num\">" + Esc(JsonText(a.value("value", nlohmann::json()))) +
               "</td><td class=\"num\">" + Esc(JsonText(a.value("prior", nlohmann::json()))) + "</td><td>" +
               (identified ? "yes" : "<b>no: prior kept</b>") + "</td><td>" +
               Esc(JsonText(a.value("interval", nlohmann::json()))) + "</td><td class=\"num\">" +
               Esc(JsonText(a.value("n_lower", nlohmann::json()))) + " / " +
               Esc(JsonText(a.value("n_upper", nlohmann::json()))) + "</td><td>" +
               Esc(a.value("why", std::string())) + "</td></tr>";
        }
        h += "</table>\n";
      }
      if (f.contains("in_sample") && f["in_sample"].is_object()) {
        const nlohmann::json& s = f["in_sample"];
        if (s.contains("prior")) h += AgreementHtml(s["prior"], "calibration examples, prior τmax");
        if (s.contains("fitted")) h += AgreementHtml(s["fitted"], "calibration examples, fitted τmax");
      }
      if (f.contains("held_out") && f["held_out"].is_object()) {
        const nlohmann::json& s = f["held_out"];
        if (s.contains("confusion_before")) h += AgreementHtml(s["confusion_before"], "held-out objects, prior τmax");
        if (s.contains("confusion_after")) h += AgreementHtml(s["confusion_after"], "held-out objects, fitted τmax");
      } else {
        h += "<p class=\"muted\">No held-out figures (cross-validation needs two or more objects).</p>\n";
      }
      if (f.contains("warnings") && f["warnings"].is_array() && !f["warnings"].empty()) {
        h += "<ul>";
        for (const nlohmann::json& w : f["warnings"])
          h += "<li>" + Esc(w.is_string() ? w.get<std::string>() : w.dump()) + "</li>";
        h += "</ul>\n";
      }
    }
  }

  if (pairing) {
    h += "<h2>Disagreements</h2>\n";
    h += "<p>" + std::to_string(false_stable.size()) + " rollouts the analysis calls stable were not; " +
         std::to_string(false_unstable.size()) + " it calls unstable held.</p>\n";
    if (!strips.empty()) {
      h += "<p class=\"muted\">The most confident wrong predictions (lowest margin among the "
           "first kind, highest among the second), one filmstrip per grasp, replayed from one "
           "fixed camera. The middle frame is the same test cut short (lift: at the top of the "
           "rise; hold: half the time; slide: a hand that stops at half the distance).</p>\n";
      for (const StripHtml& s : strips) h += s.html;
    } else if (!false_stable.empty() || !false_unstable.empty()) {
      h += "<p class=\"muted\">No filmstrips: " +
           std::string(draw ? "none requested." : "they need the object's scene.") + "</p>\n";
    }
  }

  // The grasp table.
  h += "<h2>All grasps</h2>\n<p class=\"muted\">Click a column to sort. Margins: max_i |τ_G,i| / "
       "τmax_i (≤ 1 stable). Ranks among cluster representatives (1 = best).</p>\n";
  h += "<div class=\"scroll\"><table class=\"sortable\" id=\"grasps\"><thead><tr>"
       "<th data-num>#</th><th>id</th><th>class</th><th data-num>lift margin</th>"
       "<th data-num>slide margin</th><th data-num>worst slide θ [°]</th><th data-num>width [mm]</th>"
       "<th data-num>cluster</th><th data-num>lift rank</th><th data-num>slide rank</th>"
       "<th>recommended</th>";
  if (input.rollouts) h += "<th data-num>lift</th><th data-num>hold</th><th data-num>slide</th>";
  h += "</tr></thead><tbody>\n";
  const double slide_step_deg = 360.0 / std::max(1, analysis.options.slide_directions);
  for (size_t i = 0; i < analysis.grasps.size(); ++i) {
    const GraspAnalysis& g = analysis.grasps[i];
    const GraspClass gc = ClassOf(g);
    const std::string rank = g.rank_lift > 0 ? std::to_string(g.rank_lift) : std::string();
    const std::string rank_s = g.rank_slide > 0 ? std::to_string(g.rank_slide) : std::string();
    std::string rec;
    if (g.recommended_lift) rec += "lift";
    if (g.recommended_slide) rec += rec.empty() ? "slide" : ", slide";
    h += "<tr><td class=\"num\">" + std::to_string(i + 1) + "</td><td>" + Esc(g.grasp.id) +
         "</td><td data-v=\"" + std::to_string(static_cast<int>(gc)) + "\">" +
         Swatch(HexColour(GraspClassColour(gc))) + GraspClassLabel(gc) + "</td><td class=\"num\" data-v=\"" +
         FormatSig(g.lift.margin, 10) + "\">" + FormatSig(g.lift.margin, 3) +
         "</td><td class=\"num\" data-v=\"" + FormatSig(g.slide.margin, 10) + "\">" +
         FormatSig(g.slide.margin, 3) + "</td><td class=\"num\">" +
         FormatSig(g.slide.worst_direction * slide_step_deg, 4) + "</td><td class=\"num\">" +
         FormatFixed(g.grasp.width_m * 1000, 1) + "</td><td class=\"num\">" + std::to_string(g.cluster) +
         "</td><td class=\"num\">" + rank + "</td><td class=\"num\">" + rank_s + "</td><td>" + rec + "</td>";
    if (input.rollouts) {
      for (int t = 0; t < kNumTestKinds; ++t) {
        const TestCell c = OutcomeCell(records_of[i][static_cast<size_t>(t)]);
        h += "<td" + (c.cls.empty() ? std::string() : " class=\"" + c.cls + "\"") + " data-v=\"" +
             c.sort + "\">" + c.html + "</td>";
      }
    }
    h += "</tr>\n";
  }
  h += "</tbody></table></div>\n";
  h += "<p class=\"muted\">Written by graspscore. Every image is a PNG file next to this page; the "
       "page loads nothing from the network.</p>\n";
  h += "<script>" + std::string(kScript) + "</script>\n</body>\n</html>\n";

  {
    const std::string tmp = summary.index_html + ".tmp";
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) ThrowInput(summary.index_html, "", "cannot write the report");
    out << h;
    out.close();
    if (!out) ThrowInput(summary.index_html, "", "cannot write the report");
    std::filesystem::rename(tmp, summary.index_html, ec);
    if (ec) ThrowInput(summary.index_html, "", "cannot write the report: " + ec.message());
  }
  if (draw) {
    summary.renders = context->render_count() - renders_before;
    summary.render_ms = context->render_ms() - render_ms_before;
    summary.filmstrip_sim_ms = filmstrip_ms - filmstrip_render_ms;
  }
  summary.total_ms = MsSince(start);
  return summary;
}

}  // namespace graspscore
