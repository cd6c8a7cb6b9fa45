#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "graspbench/sim/grasp_execution.hpp"
#include "graspbench/trials/stats.hpp"
#include "graspbench/trials/trial.hpp"
#include "html_escape.hpp"

namespace graspbench::trials {
using nlohmann::json;

namespace {

std::string esc(const std::string& s) { return htmlEscape(s); }

std::string num(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// Per-record attempts in a uniform shape: a clutter round's "attempts", or the record itself.
std::vector<const json*> attemptsOf(const json& rec) {
  std::vector<const json*> out;
  if (rec.contains("attempts"))
    for (const json& a : rec["attempts"]) out.push_back(&a);
  else
    out.push_back(&rec);
  return out;
}

/// An attempt's "reason" code as the enum (a record without one counts as an error). Throws
/// std::invalid_argument naming the trial and the code when the code is not one of sim::allFailureReasons().
sim::FailureReason recordedReason(const json& attempt, const json& record) {
  const std::string code = attempt.value("reason", sim::toString(sim::FailureReason::Error));
  if (auto reason = sim::parseFailureReason(code)) return *reason;
  throw std::invalid_argument("trial " + record.value("trial", json()).dump() + ": reason: unknown code '" + code +
                              "'");
}

}  // namespace

json shakeJson(const sim::ShakeOptions& o) {
  return {{"translation_amplitude", o.translation_amplitude},
          {"translation_frequency", o.translation_frequency},
          {"rotation_amplitude", o.rotation_amplitude},
          {"rotation_frequency", o.rotation_frequency},
          {"cycles", o.cycles},
          {"knots_per_cycle", o.knots_per_cycle}};
}

std::optional<sim::ShakeOptions> shakeFromProvenance(const json& provenance) {
  if (!provenance.is_object() || !provenance.contains("shake")) return std::nullopt;
  const json& j = provenance["shake"];
  if (!j.is_object())
    throw std::invalid_argument("provenance.shake: expected an object of shake settings, got " + j.dump());
  sim::ShakeOptions o;
  o.enabled = true;
  auto number = [&](const char* key, double& out) {
    if (!j.contains(key) || !j[key].is_number())
      throw std::invalid_argument(std::string("provenance.shake.") + key + ": expected a number, got " +
                                  (j.contains(key) ? j[key].dump() : "nothing"));
    out = j[key].get<double>();
  };
  auto integer = [&](const char* key, int& out) {
    if (!j.contains(key) || !j[key].is_number_integer())
      throw std::invalid_argument(std::string("provenance.shake.") + key + ": expected an integer, got " +
                                  (j.contains(key) ? j[key].dump() : "nothing"));
    out = j[key].get<int>();
  };
  number("translation_amplitude", o.translation_amplitude);
  number("translation_frequency", o.translation_frequency);
  number("rotation_amplitude", o.rotation_amplitude);
  number("rotation_frequency", o.rotation_frequency);
  integer("cycles", o.cycles);
  integer("knots_per_cycle", o.knots_per_cycle);
  return o;
}

namespace {

/// Every failure reason at 0. Without a shake its reason cannot occur and is left out: such summaries stay as
/// they were.
json zeroReasonCounts(bool shake) {
  json reasons = json::object();
  for (sim::FailureReason r : sim::allFailureReasons())
    if (r != sim::FailureReason::None && (shake || r != sim::FailureReason::DroppedDuringShake))
      reasons[sim::toString(r)] = 0;
  return reasons;
}

/// The counts and times summarize() adds up over the records' attempts.
struct Tally {
  json reasons;                                                    // code -> failed attempts
  std::map<std::string, std::pair<int, int>> per_object, per_tag;  // name -> (attempts, successes)
  std::map<std::string, std::pair<int, int>> per_object_shake;     // name -> (held, survived the shake)
  int attempts = 0, successes = 0, tried = 0, placed = 0, cleared = 0, rounds_cleared = 0;
  int held = 0, survived_shake = 0;
  double t_reset = 0, t_render = 0, t_detect = 0, t_execute = 0, sim_exec = 0, sim_reset = 0, trial_wall = 0;
};

void tallyAttempt(const json& a, const json& rec, bool shake, Tally& t) {
  ++t.attempts;
  const bool ok = a.value("outcome", "") == "success";
  t.successes += ok;
  if (!ok) {
    const std::string code = sim::toString(recordedReason(a, rec));
    t.reasons[code] = t.reasons.value(code, 0) + 1;
  }
  std::string obj = a.value("object", "");
  if (obj.empty()) obj = "(none)";
  auto& po = t.per_object[obj];
  ++po.first;
  po.second += ok;
  if (shake) {
    const json stages = a.value("stages", json::object());
    const bool was_held = stages.value("held", false), shaken = was_held && stages.value("shaken", false);
    t.held += was_held;
    t.survived_shake += shaken;
    t.per_object_shake[obj].first += was_held;
    t.per_object_shake[obj].second += shaken;
  }
  for (const json& tag : a.value("object_tags", json::array())) {
    auto& pt = t.per_tag[tag.get<std::string>()];
    ++pt.first;
    pt.second += ok;
  }
  t.tried += a.value("candidates_tried", 0);
  const json times = a.value("times", json::object());
  t.t_reset += times.value("reset", 0.0);
  t.t_render += times.value("render", 0.0);
  t.t_detect += times.value("detect", 0.0);
  t.t_execute += times.value("execute", 0.0);
  t.sim_exec += times.value("execute_sim", 0.0);
  t.sim_reset += times.value("reset_sim", 0.0);
}

Tally tallyRecords(const std::vector<json>& records, const Provenance& p) {
  const bool shake = p.shake.has_value();
  Tally t;
  t.reasons = zeroReasonCounts(shake);
  for (const json& rec : records) {
    t.trial_wall += rec.value("wall_seconds", 0.0);
    for (const json* a : attemptsOf(rec)) tallyAttempt(*a, rec, shake, t);
    if (p.clutter) {
      t.placed += static_cast<int>(rec.value("objects_placed", json::array()).size());
      t.cleared += rec.value("cleared", 0);
      t.rounds_cleared += rec.value("outcome", "") == "success";
    }
  }
  return t;
}

json perObjectJson(const Tally& t, bool shake) {
  json po = json::object();
  for (const auto& [name, c] : t.per_object) {
    po[name] = {
        {"trials", c.first}, {"successes", c.second}, {"success_rate", c.first ? double(c.second) / c.first : 0.0}};
    if (shake) {  // every object an attempt was made on has its shake counts
      po[name]["held"] = t.per_object_shake.at(name).first;
      po[name]["survived_shake"] = t.per_object_shake.at(name).second;
    }
  }
  return po;
}

json perTagJson(const Tally& t) {
  json pt = json::object();
  for (const auto& [name, c] : t.per_tag)
    pt[name] = {{"trials", c.first},
                {"successes", c.second},
                {"success_rate", c.first ? double(c.second) / c.first : 0.0},
                {"wilson95", {wilsonInterval(c.second, c.first).first, wilsonInterval(c.second, c.first).second}}};
  return pt;
}

/// Wall, trial, stage and simulated times, and the physics real-time factor.
void addTimes(json& s, const Tally& t, double wall_seconds) {
  s["wall_seconds"] = wall_seconds;
  s["trial_seconds"] = t.trial_wall;
  const double stage_total = t.t_reset + t.t_render + t.t_detect + t.t_execute;
  s["stage_seconds"] = {{"reset", t.t_reset}, {"render", t.t_render}, {"detect", t.t_detect}, {"execute", t.t_execute}};
  auto share = [&](double v) { return stage_total > 0 ? v / stage_total : 0.0; };
  s["stage_share"] = {{"reset", share(t.t_reset)},
                      {"render", share(t.t_render)},
                      {"detect", share(t.t_detect)},
                      {"execute", share(t.t_execute)}};
  s["sim_seconds"] = t.sim_exec + t.sim_reset;
  s["real_time_factor"] = (t.t_reset + t.t_execute) > 0 ? (t.sim_exec + t.sim_reset) / (t.t_reset + t.t_execute) : 0.0;
}

void addProvenance(json& s, const Provenance& p, bool ground_truth) {
  s["detector"] = p.detector;
  s["ground_truth"] = ground_truth;
  s["model"] = p.model_path;
  s["model_hash"] = p.model_hash;
  s["scene"] = {{"name", p.scene_name}, {"path", p.scene_path}, {"hash", p.scene_hash}};
  s["seed"] = p.seed;
  s["policy"] = p.policy;
  s["clutter"] = p.clutter;
  s["git_commit"] = p.git_commit;
}

}  // namespace

json summarize(const std::vector<json>& records, const Provenance& p, bool ground_truth, double wall_seconds) {
  const bool shake = p.shake.has_value();
  const Tally t = tallyRecords(records, p);
  json s;
  s["trials"] = records.size();
  if (p.clutter) s["attempts"] = t.attempts;
  s["successes"] = t.successes;
  s["success_rate"] = t.attempts ? double(t.successes) / t.attempts : 0.0;
  const auto w = wilsonInterval(t.successes, t.attempts);
  s["wilson95"] = {w.first, w.second};
  s["reasons"] = t.reasons;
  s["per_object"] = perObjectJson(t, shake);
  if (shake) {
    // Of the attempts that passed the hold, how many also survived the shake (a success needs both).
    s["shake"] = shakeJson(*p.shake);
    s["shake_survival"] = {
        {"held", t.held}, {"survived", t.survived_shake}, {"rate", t.held ? double(t.survived_shake) / t.held : 0.0}};
  }
  s["per_tag"] = perTagJson(t);
  if (p.clutter) {
    s["objects_placed"] = t.placed;
    s["objects_cleared"] = t.cleared;
    s["percent_cleared"] = t.placed ? 100.0 * t.cleared / t.placed : 0.0;
    s["rounds_cleared"] = t.rounds_cleared;
  }
  addTimes(s, t, wall_seconds);
  s["candidates_tried_mean"] = t.attempts ? double(t.tried) / t.attempts : 0.0;
  addProvenance(s, p, ground_truth);
  return s;
}

RunResult writeSummaryAndReport(const std::filesystem::path& dir, const std::vector<std::string>& lines,
                                const Provenance& p, bool ground_truth, double wall_seconds, bool thumbnails,
                                const json& extra) {
  std::vector<json> recs;
  std::set<int> seen;
  for (const std::string& line : lines) {
    json j = json::parse(line);
    if (seen.insert(j["trial"].get<int>()).second) recs.push_back(std::move(j));
  }
  std::sort(recs.begin(), recs.end(),
            [](const json& a, const json& b) { return a["trial"].get<int>() < b["trial"].get<int>(); });

  json summary = summarize(recs, p, ground_truth, wall_seconds);
  for (const auto& [k, v] : extra.items()) summary[k] = v;
  RunResult res;
  res.trials = static_cast<int>(recs.size());
  res.wall_seconds = wall_seconds;
  res.successes = summary["successes"].get<int>();
  res.attempts = summary.value("attempts", res.trials);
  res.success_rate = summary["success_rate"].get<double>();
  res.wilson95 = {summary["wilson95"][0].get<double>(), summary["wilson95"][1].get<double>()};
  for (auto& [k, v] : summary["reasons"].items()) res.reasons[sim::parseFailureReason(k).value()] = v.get<int>();
  res.percent_cleared = summary.value("percent_cleared", 0.0);
  if (summary.contains("shake_survival"))
    res.held_and_survived_shake =
        std::make_pair(summary["shake_survival"]["held"].get<int>(), summary["shake_survival"]["survived"].get<int>());
  res.records_path = (dir / "trials.jsonl").string();
  res.summary_path = (dir / "summary.json").string();
  res.report_path = (dir / "report.html").string();
  {
    std::ofstream s(res.summary_path);
    s << summary.dump(2) << '\n';
    if (!s) throw std::runtime_error(res.summary_path + ": write failed");
  }
  {
    std::ofstream h(res.report_path);
    h << reportHtml(summary, recs, thumbnails);
    if (!h) throw std::runtime_error(res.report_path + ": write failed");
  }
  return res;
}

namespace {

void writeHead(std::ostream& h, const json& s) {
  const std::string detector = s.value("detector", "");
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>graspbench trials: " << esc(detector)
    << " on " << esc(s["scene"].value("name", "")) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;margin:1.5em;color:#222}table{border-collapse:collapse}td,th{padding:2px 10px;"
       "border-bottom:1px solid #ddd;text-align:left}.grid{display:flex;flex-wrap:wrap;gap:10px}.card{width:250px;"
       "font-size:12px}.card "
       "img{width:250px;display:block}.ok{color:#1a7f37}.bad{color:#c62828}\n</style></head><body>\n";
  h << "<h1>" << esc(detector) << (s.value("ground_truth", false) ? " (ground truth: an upper bound)" : "") << " on "
    << esc(s["scene"].value("name", "")) << "</h1>\n";
}

void row(std::ostream& h, const std::string& k, const std::string& v) {
  h << "<tr><th>" << esc(k) << "</th><td>" << esc(v) << "</td></tr>\n";
}

/// The summary table's first rows: counts, rate, percent cleared and the shake.
void writeOutcomeRows(std::ostream& h, const json& s, int successes, int attempts) {
  const bool clutter = s.value("clutter", false);
  row(h, clutter ? "rounds" : "trials", std::to_string(s.value("trials", 0)));
  if (clutter) row(h, "grasp attempts", std::to_string(attempts));
  row(h, "successes", std::to_string(successes));
  row(h, "success rate",
      num(100 * s.value("success_rate", 0.0), 1) + "% (Wilson 95%: " + num(100 * s["wilson95"][0].get<double>(), 1) +
          "% to " + num(100 * s["wilson95"][1].get<double>(), 1) + "%)");
  if (clutter) row(h, "percent cleared", num(s.value("percent_cleared", 0.0), 1) + "%");
  if (s.contains("shake_survival")) {
    const json& sv = s["shake_survival"];
    const json& sh = s["shake"];
    row(h, "survived shake",
        std::to_string(sv.value("survived", 0)) + " of " + std::to_string(sv.value("held", 0)) + " held (" +
            num(100 * sv.value("rate", 0.0), 1) + "%)");
    row(h, "shake",
        "x, y, z: " + num(100 * sh.value("translation_amplitude", 0.0), 1) + " cm at " +
            num(sh.value("translation_frequency", 0.0), 2) + " Hz; about the closing axis: " +
            num(sh.value("rotation_amplitude", 0.0), 2) + " rad at " + num(sh.value("rotation_frequency", 0.0), 2) +
            " Hz; " + std::to_string(sh.value("cycles", 0)) + " cycles each");
  }
}

/// The summary table's remaining rows: what ran, where and how long.
void writeRunRows(std::ostream& h, const json& s) {
  row(h, "policy", s.value("policy", ""));
  row(h, "seed", std::to_string(s.value("seed", 0ull)));
  row(h, "scene", s["scene"].value("path", "") + " (hash " + s["scene"].value("hash", "") + ")");
  if (!s.value("model", std::string()).empty())
    row(h, "model", s.value("model", "") + " (hash " + s.value("model_hash", "") + ")");
  row(h, "git commit", s.value("git_commit", ""));
  if (s.contains("merge")) {  // graspbench merge: the shards ran elsewhere
    const json& m = s["merge"];
    row(h, "merged from", std::to_string(m.value("shards", json::array()).size()) + " shard folders");
    if (m.value("partial", false))
      row(h, "missing trials",
          m.value("missing_ranges", std::string()) + " (" + std::to_string(m["missing"].size()) + " of " +
              std::to_string(s["shard"].value("run_trials", 0)) + ")");
    row(h, "wall time",
        num(s.value("wall_seconds", 0.0), 1) + " s (the longest shard; " + num(m.value("wall_seconds_sum", 0.0), 1) +
            " s summed over the shards)");
  } else {
    row(h, "wall time", num(s.value("wall_seconds", 0.0), 1) + " s (this invocation)");
  }
  if (const json sh = s.value("shard", json::object()); sh.value("count", 1) > 1)
    row(h, "shard",
        std::to_string(sh.value("index", 0)) + "/" + std::to_string(sh.value("count", 1)) + " of " +
            std::to_string(sh.value("run_trials", 0)) + " trials (indices t with t mod " +
            std::to_string(sh.value("count", 1)) + " = " + std::to_string(sh.value("index", 0)) + ")");
  const json sh = s["stage_share"];
  row(h, "time per stage",
      "reset " + num(100 * sh.value("reset", 0.0), 1) + "%, render " + num(100 * sh.value("render", 0.0), 1) +
          "%, detect " + num(100 * sh.value("detect", 0.0), 1) + "%, execute " +
          num(100 * sh.value("execute", 0.0), 1) + "%");
  row(h, "physics real-time factor", num(s.value("real_time_factor", 0.0), 2) + "x");
}

/// Outcome chart: one bar per outcome (success and each reason with a count), inline SVG.
void writeOutcomeChart(std::ostream& h, const json& s, int successes, int attempts) {
  std::vector<std::pair<std::string, int>> bars{{"success", successes}};
  for (const auto& [k, v] : s["reasons"].items())
    if (v.get<int>() > 0) bars.emplace_back(k, v.get<int>());
  const int bar_h = 22, label_w = 190, chart_w = 420;
  const int max_count = std::max(
      1, std::max_element(bars.begin(), bars.end(), [](auto& a, auto& b) { return a.second < b.second; })->second);
  h << "<h2>Outcomes</h2>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << label_w + chart_w + 80
    << "\" height=\"" << bar_h * int(bars.size()) + 10 << "\" role=\"img\" aria-label=\"outcome counts\">\n";
  for (size_t i = 0; i < bars.size(); ++i) {
    const int y = int(i) * bar_h + 5;
    const int w = int(std::lround(double(chart_w) * bars[i].second / max_count));
    const char* colour = i == 0 ? "#2e7d32" : "#c62828";
    h << "<text x=\"" << label_w - 6 << "\" y=\"" << y + 15 << "\" text-anchor=\"end\" font-size=\"13\">"
      << esc(bars[i].first) << "</text><rect x=\"" << label_w << "\" y=\"" << y << "\" width=\"" << w << "\" height=\""
      << bar_h - 4 << "\" fill=\"" << colour << "\"/><text x=\"" << label_w + w + 5 << "\" y=\"" << y + 15
      << "\" font-size=\"13\">" << bars[i].second << " (" << num(attempts ? 100.0 * bars[i].second / attempts : 0.0, 1)
      << "%)</text>\n";
  }
  h << "</svg>\n";
}

/// The per-object table and, when the objects have tags, the per-tag one.
void writeBreakdownTables(std::ostream& h, const json& s) {
  const bool clutter = s.value("clutter", false);
  const bool shake = s.contains("shake_survival");
  h << "<h2>Per object</h2>\n<table><tr><th>object</th><th>" << (clutter ? "attempts" : "trials")
    << "</th><th>successes</th><th>rate</th>" << (shake ? "<th>survived shake</th>" : "") << "</tr>\n";
  for (const auto& [name, v] : s["per_object"].items()) {
    h << "<tr><td>" << esc(name) << "</td><td>" << v.value("trials", 0) << "</td><td>" << v.value("successes", 0)
      << "</td><td>" << num(100 * v.value("success_rate", 0.0), 1) << "%</td>";
    if (shake) h << "<td>" << v.value("survived_shake", 0) << " of " << v.value("held", 0) << " held</td>";
    h << "</tr>\n";
  }
  h << "</table>\n";
  if (!s["per_tag"].empty()) {
    h << "<h2>Per object tag</h2>\n<table><tr><th>tag</th><th>" << (clutter ? "attempts" : "trials")
      << "</th><th>successes</th><th>rate (Wilson 95%)</th></tr>\n";
    for (const auto& [name, v] : s["per_tag"].items())
      h << "<tr><td>" << esc(name) << "</td><td>" << v.value("trials", 0) << "</td><td>" << v.value("successes", 0)
        << "</td><td>" << num(100 * v.value("success_rate", 0.0), 1) << "% ("
        << num(100 * v["wilson95"][0].get<double>(), 1) << "% to " << num(100 * v["wilson95"][1].get<double>(), 1)
        << "%)</td></tr>\n";
    h << "</table>\n";
  }
}

/// One card per trial: its thumbnail, object, outcome and candidates tried.
void writeTrialCards(std::ostream& h, const std::vector<json>& records, bool clutter, bool thumbnails) {
  h << "<h2>Trials</h2>\n<p>Yellow: all candidates; green/red: the executed grasp (success/failure).</p>\n<div "
       "class=\"grid\">\n";
  for (const json& r : records) {
    const int t = r.value("trial", 0);
    char name[32];
    std::snprintf(name, sizeof name, "thumbs/%04d.jpg", t);
    const bool ok = r.value("outcome", "") == "success";
    h << "<div class=\"card\">";
    if (thumbnails) h << "<img src=\"" << name << "\" alt=\"trial " << t << "\" loading=\"lazy\">";
    h << "<b>trial " << t << "</b> " << esc(r.value("object", "")) << "<br><span class=\"" << (ok ? "ok" : "bad")
      << "\">" << (ok ? "success" : esc(r.value("reason", ""))) << "</span>";
    if (clutter) h << " — cleared " << r.value("cleared", 0) << "/" << r.value("objects_placed", json::array()).size();
    if (!ok && !r.value("detail", std::string()).empty()) h << "<br>" << esc(r.value("detail", ""));
    h << "<br>candidates tried " << r.value("candidates_tried", 0) << "</div>\n";
  }
  h << "</div>\n";
}

}  // namespace

std::string reportHtml(const json& s, const std::vector<json>& records, bool thumbnails) {
  std::ostringstream h;
  const int successes = s.value("successes", 0);
  const int attempts = s.value("attempts", s.value("trials", 0));
  writeHead(h, s);
  h << "<table>\n";
  writeOutcomeRows(h, s, successes, attempts);
  writeRunRows(h, s);
  h << "</table>\n";
  writeOutcomeChart(h, s, successes, attempts);
  writeBreakdownTables(h, s);
  writeTrialCards(h, records, s.value("clutter", false), thumbnails);
  h << "</body></html>\n";
  return h.str();
}

}  // namespace graspbench::trials
