#include "experiments/thesis_table/report.h"

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "analyzer/json_util.h"
#include "experiments/thesis_table/film.h"
#include "renders/html.h"

namespace graspscore {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

std::string Fixed(const nlohmann::json& v, int decimals) {
  return FormatFixed(v.is_number() ? v.get<double>() : std::nan(""), decimals);
}

// One clause on a trial of ours that did not do as well as the baseline's mean.
std::string TrialClause(const TrialResult& t) {
  std::string s = "trial " + std::to_string(t.trial + 1) + ": ";
  if (t.slid)
    s += "slid with " + t.slide_grasp + " (" + OutcomeName(t.slide_outcome) + ", turned " +
         FormatFixed(kDeg * t.slide_rotation_rad, 1) + "° in the hand), ";
  if (t.grasp.empty()) return s + t.plan_note;
  s += "lifted with " + t.grasp + " (" + (t.predicted_stable ? "predicted stable" : "predicted unstable") +
       ", lift margin " + FormatFixed(t.lift_margin, 2) + "): ";
  if (!t.pick.grasped) return s + "not grasped (" + t.pick.reason + ")";
  return s + OutcomeName(t.pick.outcome) + ", ΔR " + FormatFixed(kDeg * t.pick.rotation_rad, 1) + "° at the end" +
         (t.pick.contacts.palm ? ", the object touched the palm" : "") +
         (t.held ? "" : " (" + t.pick.reason + ")");
}

}  // namespace

namespace {

// The grasps a method lifted, with how often they held: "g0030 (predicted unstable, lift margin
// 2.76, held 5 of 5)".
std::string GraspsOf(const std::vector<TrialResult>& trials, PickMethod m) {
  std::map<std::string, std::pair<const TrialResult*, int>> seen;  // grasp → (a trial, held)
  std::vector<std::string> order;
  int n = 0;
  for (const TrialResult& t : trials) {
    if (t.method != m || t.grasp.empty()) continue;
    ++n;
    if (!seen.count(t.grasp)) order.push_back(t.grasp), seen[t.grasp] = {&t, 0};
    seen[t.grasp].second += t.held;
  }
  std::string s;
  for (const std::string& g : order) {
    const TrialResult& t = *seen[g].first;
    s += (s.empty() ? "" : ", ") + g + " (predicted " + (t.predicted_stable ? "stable" : "unstable") +
         ", lift margin " + FormatFixed(t.lift_margin, 2) + ")";
  }
  return s;
}

}  // namespace

std::string WhyNotBetter(const nlohmann::json& row, const std::vector<TrialResult>& trials, double rotated_rad) {
  const double baseline = row["baseline"].get<double>();
  if (row["ours"].get<double>() >= baseline && row["ours_drops"].get<int>() == 0) return "";
  bool all_within = true;
  for (const TrialResult& t : trials) all_within &= t.held && t.pick.rotation_rad <= rotated_rad;
  std::string s;
  if (all_within) {
    s = "both methods held the object in every trial with ΔR below the " + FormatFixed(kDeg * rotated_rad, 0) +
        "° rotation threshold (median baseline " + Fixed(row["baseline_median_dR_deg"], 2) + "°, ours " +
        Fixed(row["ours_median_dR_deg"], 2) + "°): both are stable, and 1/ΔR ranks sub-degree differences. Baseline: " +
        GraspsOf(trials, PickMethod::kBaseline) + "; ours: " + GraspsOf(trials, PickMethod::kOurs);
    for (const TrialResult& t : trials)
      if (t.method == PickMethod::kBaseline && !t.predicted_stable) {
        s += ". The baseline's grasp, predicted unstable, held: the analysis is conservative for it";
        break;
      }
    return s;
  }
  for (const TrialResult& t : trials)
    if (t.method == PickMethod::kOurs && (!t.held || t.stability < baseline))
      s += (s.empty() ? "" : "; ") + TrialClause(t);
  return s;
}

nlohmann::json TolerancesJson(const TrialTolerances& t) {
  return {{"placement_m", t.placement_m}, {"placement_deg", kDeg * t.placement_rad},
          {"pose_noise_m", t.pose_noise_m}, {"pose_noise_deg", kDeg * t.pose_noise_rad}};
}

nlohmann::json TableSummary(const nlohmann::json& rows) {
  int better = 0, bd = 0, od = 0;
  double bm = 0, om = 0;
  for (const nlohmann::json& r : rows) {
    better += r["ours_at_least_baseline"].get<bool>();
    bd += r["baseline_drops"].get<int>();
    od += r["ours_drops"].get<int>();
    bm += r["baseline"].get<double>();
    om += r["ours"].get<double>();
  }
  const double n = std::max<double>(1, static_cast<double>(rows.size()));
  return {{"objects", rows.size()}, {"ours_at_least_baseline", better}, {"baseline_drops", bd}, {"ours_drops", od},
          {"baseline_mean", bm / n}, {"ours_mean", om / n}};
}

std::string TableMarkdown(const nlohmann::json& doc) {
  std::string md = "| # | object | mass [kg] | baseline | ours | drops (b / o) | median ΔR [°] (b / o) | ours slid | "
                   "thesis baseline | thesis ours |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const nlohmann::json& r : doc["rows"])
    md += "| " + std::to_string(r["scene"].get<int>()) + " | " + r["object"].get<std::string>() + " | " +
          Fixed(r["mass"], 2) + " | " + Fixed(r["baseline"], 1) + " | " + Fixed(r["ours"], 1) + " | " +
          std::to_string(r["baseline_drops"].get<int>()) + " / " + std::to_string(r["ours_drops"].get<int>()) + " | " +
          Fixed(r["baseline_median_dR_deg"], 1) + " / " + Fixed(r["ours_median_dR_deg"], 1) + " | " +
          std::to_string(r["ours_slid"].get<int>()) + " / " + std::to_string(r["trials"].get<int>()) + " | " +
          Fixed(r["thesis_baseline"], 2) + " | " + Fixed(r["thesis_ours"], 2) + " |\n";
  const nlohmann::json& s = doc["summary"];
  md += "\nStability 1/ΔR [1/rad], mean of " + std::to_string(doc["trials"].get<int>()) +
        " trials; 0 when the object is not in the hand at the end. Ours ≥ baseline on " +
        std::to_string(s["ours_at_least_baseline"].get<int>()) + " of " + std::to_string(s["objects"].get<size_t>()) +
        " objects; objects not held at the end: baseline " + std::to_string(s["baseline_drops"].get<int>()) +
        ", ours " + std::to_string(s["ours_drops"].get<int>()) + ".\n";
  for (const nlohmann::json& r : doc["rows"])
    if (!r["why"].get<std::string>().empty())
      md += "\n- **" + r["object"].get<std::string>() + "** (ours below the baseline or not held): " +
            r["why"].get<std::string>() + "\n";
  return md;
}

namespace {

std::string HtmlTable(const nlohmann::json& doc) {
  std::string h = "<table><tr><th>#</th><th>object</th><th>mass [kg]</th><th>baseline</th><th>ours</th>"
                  "<th>drops b / o</th><th>median ΔR [°] b / o</th><th>ours slid</th><th>thesis baseline</th>"
                  "<th>thesis ours</th></tr>\n";
  for (const nlohmann::json& r : doc["rows"])
    h += "<tr><td>" + std::to_string(r["scene"].get<int>()) + "</td><td><a href=\"#" +
         HtmlEscape(r["object"].get<std::string>()) + "\">" + HtmlEscape(r["object"].get<std::string>()) +
         "</a></td><td>" + Fixed(r["mass"], 2) + "</td><td>" + Fixed(r["baseline"], 1) + "</td><td>" +
         Fixed(r["ours"], 1) + "</td><td>" + std::to_string(r["baseline_drops"].get<int>()) + " / " +
         std::to_string(r["ours_drops"].get<int>()) + "</td><td>" + Fixed(r["baseline_median_dR_deg"], 1) + " / " +
         Fixed(r["ours_median_dR_deg"], 1) + "</td><td>" + std::to_string(r["ours_slid"].get<int>()) + "</td><td>" +
         Fixed(r["thesis_baseline"], 2) + "</td><td>" + Fixed(r["thesis_ours"], 2) + "</td></tr>\n";
  return h + "</table>\n";
}

// A trial's frames written under DIR/film and shown as a row of figures.
std::string FilmHtml(const TrialFilm& film, const std::string& stem, const std::string& out_dir) {
  std::string h = "<div class=\"film\">";
  for (size_t f = 0; f < film.frames.size(); ++f) {
    const std::string name = "film/" + stem + "_" + std::to_string(f + 1) + ".png";
    WritePng((std::filesystem::path(out_dir) / name).string(), film.frames[f]);
    h += "<figure><img src=\"" + name + "\" alt=\"" + HtmlEscape(film.labels[f]) + "\" width=\"" +
         std::to_string(film.frames[f].width) + "\"><figcaption>" + HtmlEscape(film.labels[f]) +
         "</figcaption></figure>";
  }
  return h + "</div>\n";
}

}  // namespace

void WriteThesisReport(const nlohmann::json& doc, const std::vector<ClutterScene>& scenes, const TrialSetup& setup,
                       const std::string& out_dir) {
  CreateOutputDir((std::filesystem::path(out_dir) / "film").string());
  RenderSettings rs;
  rs.width_px = 400;
  rs.height_px = 300;
  RenderContext context(rs);
  std::string h = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>graspscore: the thesis' table</title>"
                  "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px solid "
                  "#ccc;padding:2px 8px;text-align:right}.film{display:flex;flex-wrap:wrap;gap:6px}figure{margin:0}"
                  "figcaption{font-size:small}</style></head><body>\n<h1>The thesis' experiment</h1>\n<p><code>" +
                  HtmlEscape(doc["command"].get<std::string>()) + "</code></p>\n" + HtmlTable(doc);
  h += "<p>Stability 1/ΔR [1/rad], mean over trials; 0 when the object is not in the hand at the end. Scenes 1–6: "
       "the clutter leaves no stable lift grasp reachable where the object lies.</p>\n";
  for (size_t i = 0; i < scenes.size(); ++i) {
    const ClutterScene& s = scenes[i];
    const nlohmann::json& row = doc["rows"][i];
    h += "<h2 id=\"" + HtmlEscape(s.object.name) + "\">" + std::to_string(s.index) + ". " + HtmlEscape(s.object.name) +
         "</h2>\n<p>" + HtmlEscape(s.note) + "</p>\n";
    if (!row["why"].get<std::string>().empty()) h += "<p><b>Why ours is not better:</b> " + HtmlEscape(row["why"].get<std::string>()) + "</p>\n";
    for (PickMethod m : {PickMethod::kBaseline, PickMethod::kOurs}) {
      const TrialFilm film = FilmTrial(context, s, m, 0, setup);
      const TrialResult& t = film.result;
      h += "<h3>" + std::string(PickMethodName(m)) + ", trial 1: " + HtmlEscape(t.plan_note) + "; " +
           (t.grasp.empty() ? std::string("no pick")
                            : HtmlEscape(t.grasp) + " " + OutcomeName(t.pick.outcome) + ", ΔR " +
                                  FormatFixed(kDeg * t.pick.rotation_rad, 1) + "°, stability " +
                                  FormatFixed(t.stability, 1)) +
           "</h3>\n" + FilmHtml(film, s.object.name + "_" + PickMethodName(m), out_dir);
    }
  }
  WriteFileAtomically((std::filesystem::path(out_dir) / "index.html").string(), h + "</body></html>\n");
}

}  // namespace graspscore
