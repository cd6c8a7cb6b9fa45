#include "graspbench/trials/compare.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "graspbench/trials/stats.hpp"
#include "html_escape.hpp"

namespace graspbench::trials {
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const char* const kSuccessRate = "success rate";
const char* const kPercentCleared = "percent cleared";

std::string num(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string percent(double rate) { return num(100 * rate, 1) + "%"; }

std::string pValue(double p) {
  if (p < 1e-4) return "< 0.0001";
  return num(p, 4);
}

/// A markdown table cell: pipes would end the cell.
std::string cell(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
  return o;
}

class SummaryReader {
 public:
  SummaryReader(const json& j, std::string file) : j_(j), file_(std::move(file)) {}

  const json& at(const json& parent, const std::string& key, const std::string& where) const {
    if (!parent.is_object() || !parent.contains(key)) fail(where + key, "a value", "nothing");
    return parent[key];
  }
  std::string string(const std::string& key, const json* parent = nullptr, const std::string& where = "") const {
    const json& v = at(parent ? *parent : j_, key, where);
    if (!v.is_string()) fail(where + key, "a string", v.dump());
    return v.get<std::string>();
  }
  bool boolean(const std::string& key) const {
    const json& v = at(j_, key, "");
    if (!v.is_boolean()) fail(key, "true or false", v.dump());
    return v.get<bool>();
  }
  long long count(const std::string& key, const json* parent = nullptr, const std::string& where = "") const {
    const json& v = at(parent ? *parent : j_, key, where);
    if (!v.is_number_integer() || v.get<long long>() < 0) fail(where + key, "a non-negative integer", v.dump());
    return v.get<long long>();
  }
  [[noreturn]] void fail(const std::string& key, const std::string& expected, const std::string& got) const {
    throw std::invalid_argument(file_ + ": " + key + ": expected " + expected + ", got " + got);
  }

 private:
  const json& j_;
  std::string file_;
};

double successRate(const ComparedRun& r) { return r.attempts ? double(r.successes) / r.attempts : 0.0; }
double clearedRate(const ComparedRun& r) {
  return r.objects_placed ? double(r.objects_cleared) / r.objects_placed : 0.0;
}

/// The three most frequent failure reasons, "no_contact 12, collision_on_approach 5".
std::string topReasons(const ComparedRun& r) {
  std::vector<std::pair<std::string, int>> v;
  for (const auto& [code, n] : r.reasons)
    if (n > 0) v.emplace_back(code, n);
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string out;
  for (std::size_t i = 0; i < v.size() && i < 3; ++i)
    out += (i ? ", " : "") + v[i].first + " " + std::to_string(v[i].second);
  return out.empty() ? "none" : out;
}

std::string rowLabel(const ComparedRun& r) { return r.label + (r.ground_truth ? " (ground truth: upper bound)" : ""); }

std::string verdict(const PairwiseTest& t, const ProtocolTable& table) {
  if (!t.significant) return "no significant difference";
  const bool a_wins = t.rate_a > t.rate_b;
  return (a_wins ? table.runs[t.a].label : table.runs[t.b].label) + " > " +
         (a_wins ? table.runs[t.b].label : table.runs[t.a].label);
}

std::string protocolTitle(const ProtocolTable& t) {
  return "Scene " + t.scene_name + (t.clutter ? ": clutter rounds" : ": one object per trial") +
         (t.shake ? ", shaken after the hold" : "");
}

std::string methodSentence(const CompareOptions& o) {
  return "Intervals are 95% Wilson score intervals. Each pair of detectors in a protocol is compared with a two-sided "
         "pooled two-proportion z-test, once for the success rate (successes / grasp attempts) and, in clutter, once "
         "for the percent cleared (objects removed / objects placed; objects of one round are counted as independent, "
         "an approximation). The p-values of each protocol and metric are Holm-adjusted as one family; \"A > B\" means "
         "the adjusted p-value is below " +
         num(o.alpha, 2) + ".";
}

/// Notes on what makes a protocol's rows less comparable than they look.
std::vector<std::string> protocolNotes(const ProtocolTable& t) {
  std::vector<std::string> notes;
  std::set<std::uint64_t> seeds;
  std::set<int> sizes;
  for (const ComparedRun& r : t.runs) seeds.insert(r.seed), sizes.insert(r.trials);
  if (seeds.size() > 1)
    notes.push_back("The runs used different seeds, so their placements differ (unpaired samples).");
  if (sizes.size() > 1) notes.push_back("The runs have different numbers of trials.");
  if (!t.clutter)
    notes.push_back(
        "One object per trial: it is cleared exactly when the grasp succeeds, so percent cleared equals the success "
        "rate.");
  for (const ComparedRun& r : t.runs)
    if (r.ground_truth)
      notes.push_back(r.label + " reads the simulator's ground truth: an upper bound, not a competitor.");
  return notes;
}

/// Horizontal bars with Wilson error bars, one per run, on a 0–100% axis.
std::string barChart(const ProtocolTable& t, const std::string& metric) {
  const int bar_h = 24, label_w = 230, chart_w = 440, top = 8, axis_h = 26;
  const int height = top + bar_h * static_cast<int>(t.runs.size()) + axis_h;
  std::ostringstream h;
  h << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << label_w + chart_w + 70 << "\" height=\"" << height
    << "\" role=\"img\" aria-label=\"" << htmlEscape(metric) << " per detector\">\n";
  for (int tick = 0; tick <= 100; tick += 20) {
    const double x = label_w + chart_w * tick / 100.0;
    h << "<line x1=\"" << x << "\" y1=\"" << top << "\" x2=\"" << x << "\" y2=\"" << height - axis_h
      << "\" stroke=\"#ddd\"/><text x=\"" << x << "\" y=\"" << height - 8
      << "\" font-size=\"11\" text-anchor=\"middle\">" << tick << "%</text>\n";
  }
  for (std::size_t i = 0; i < t.runs.size(); ++i) {
    const ComparedRun& r = t.runs[i];
    const bool cleared = metric == kPercentCleared;
    const int k = cleared ? r.objects_cleared : r.successes, n = cleared ? r.objects_placed : r.attempts;
    const double rate = n ? double(k) / n : 0.0;
    const auto [lo, hi] = wilsonInterval(k, n);
    const double y = top + bar_h * static_cast<double>(i);
    h << "<text x=\"" << label_w - 8 << "\" y=\"" << y + 16 << "\" font-size=\"12\" text-anchor=\"end\">"
      << htmlEscape(r.label) << "</text>\n"
      << "<rect x=\"" << label_w << "\" y=\"" << y + 4 << "\" width=\"" << chart_w * rate << "\" height=\"" << bar_h - 8
      << "\" fill=\"" << (r.ground_truth ? "#9e9e9e" : "#3b6ea5") << "\"/>\n";
    const double x_lo = label_w + chart_w * lo, x_hi = label_w + chart_w * hi, y_mid = y + bar_h / 2.0;
    h << "<line x1=\"" << x_lo << "\" y1=\"" << y_mid << "\" x2=\"" << x_hi << "\" y2=\"" << y_mid
      << "\" stroke=\"#111\" stroke-width=\"1.5\"/>"
      << "<line x1=\"" << x_lo << "\" y1=\"" << y_mid - 6 << "\" x2=\"" << x_lo << "\" y2=\"" << y_mid + 6
      << "\" stroke=\"#111\" stroke-width=\"1.5\"/>"
      << "<line x1=\"" << x_hi << "\" y1=\"" << y_mid - 6 << "\" x2=\"" << x_hi << "\" y2=\"" << y_mid + 6
      << "\" stroke=\"#111\" stroke-width=\"1.5\"/>\n"
      << "<text x=\"" << std::max(x_hi, label_w + chart_w * rate) + 6 << "\" y=\"" << y + 16 << "\" font-size=\"12\">"
      << percent(rate) << "</text>\n";
  }
  h << "</svg>\n";
  return h.str();
}

}  // namespace

ComparedRun readComparedRun(const fs::path& dir, const std::string& label) {
  const fs::path file = dir / "summary.json";
  if (!fs::is_regular_file(file))
    throw std::invalid_argument(file.string() +
                                ": no such file (expected the output folder of `graspbench trials` or `merge`)");
  std::ifstream in(file);
  const json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw std::invalid_argument(file.string() + ": expected a JSON object");
  const SummaryReader read(j, file.string());

  ComparedRun r;
  r.dir = dir.string();
  r.detector = read.string("detector");
  r.model = j.contains("model") ? read.string("model") : "";
  r.clutter = read.boolean("clutter");
  r.shake = j.contains("shake");  // written only by runs with --shake
  r.ground_truth = j.contains("ground_truth") && read.boolean("ground_truth");
  r.seed = static_cast<std::uint64_t>(read.count("seed"));
  const json& scene = read.at(j, "scene", "");
  r.scene_name = read.string("name", &scene, "scene.");
  r.scene_hash = read.string("hash", &scene, "scene.");
  r.trials = static_cast<int>(read.count("trials"));
  r.successes = static_cast<int>(read.count("successes"));
  r.attempts = j.contains("attempts") ? static_cast<int>(read.count("attempts")) : r.trials;
  if (r.clutter) {
    r.objects_placed = static_cast<int>(read.count("objects_placed"));
    r.objects_cleared = static_cast<int>(read.count("objects_cleared"));
  } else {
    r.objects_placed = r.trials;  // one object per trial, removed exactly when the grasp succeeded
    r.objects_cleared = r.successes;
  }
  if (r.attempts == 0) read.fail("attempts", "> 0 (a run with grasp attempts)", "0");
  if (r.successes > r.attempts)
    read.fail("successes", "<= attempts (" + std::to_string(r.attempts) + ")", std::to_string(r.successes));
  if (r.objects_cleared > r.objects_placed)
    read.fail("objects_cleared", "<= objects_placed (" + std::to_string(r.objects_placed) + ")",
              std::to_string(r.objects_cleared));
  const json& reasons = read.at(j, "reasons", "");
  if (!reasons.is_object()) read.fail("reasons", "an object of counts", reasons.dump());
  for (const auto& [code, n] : reasons.items())
    r.reasons[code] = static_cast<int>(read.count(code, &reasons, "reasons."));

  r.label = label;
  if (r.label.empty()) r.label = r.detector + (r.model.empty() ? "" : " (" + fs::path(r.model).stem().string() + ")");
  return r;
}

std::vector<ProtocolTable> buildComparison(const std::vector<ComparedRun>& runs, const CompareOptions& o) {
  if (runs.empty()) throw std::invalid_argument("compare: expected at least one run, got none");
  if (!(o.alpha > 0 && o.alpha < 1))
    throw std::invalid_argument("compare: alpha: expected (0, 1), got " + std::to_string(o.alpha));
  std::vector<ProtocolTable> tables;
  for (const ComparedRun& r : runs) {
    auto it = std::find_if(tables.begin(), tables.end(),
                           [&](const ProtocolTable& t) { return t.scene_name == r.scene_name; });
    if (it == tables.end()) {
      tables.push_back({r.scene_name, r.scene_hash, r.clutter, r.shake, {}, {}});
      it = std::prev(tables.end());
    }
    const ComparedRun& first = it->runs.empty() ? r : it->runs.front();
    if (r.scene_hash != first.scene_hash)
      throw std::invalid_argument(r.dir + ": scene '" + r.scene_name + "' has hash " + r.scene_hash + ", but " +
                                  first.dir + " ran a scene of that name with hash " + first.scene_hash +
                                  ": different scene files (or assets) under one name are not one protocol");
    if (r.clutter != first.clutter)
      throw std::invalid_argument(r.dir + ": clutter " + (r.clutter ? "true" : "false") + " but " + first.dir +
                                  " on scene '" + r.scene_name + "' has clutter " + (first.clutter ? "true" : "false"));
    // A shaken run's successes had to survive one more stage: its rate is not the same measurement.
    if (r.shake != first.shake)
      throw std::invalid_argument(r.dir + ": " + (r.shake ? "shaken after the hold (--shake)" : "not shaken") +
                                  " but " + first.dir + " on scene '" + r.scene_name + "' was " +
                                  (first.shake ? "shaken (--shake)" : "not shaken") + "; compare runs of one protocol");
    for (const ComparedRun& other : it->runs)
      if (other.label == r.label)
        throw std::invalid_argument(r.dir + " and " + other.dir + ": both are '" + r.label + "' on scene '" +
                                    r.scene_name + "'; give them different labels (NAME=DIR)");
    it->runs.push_back(r);
  }
  for (ProtocolTable& t : tables) {
    std::vector<const char*> metrics{kSuccessRate};
    if (t.clutter) metrics.push_back(kPercentCleared);
    for (const char* metric : metrics) {
      std::vector<PairwiseTest> family;
      for (std::size_t a = 0; a < t.runs.size(); ++a)
        for (std::size_t b = a + 1; b < t.runs.size(); ++b) {
          const ComparedRun &ra = t.runs[a], &rb = t.runs[b];
          const bool cleared = metric == kPercentCleared;
          const int ka = cleared ? ra.objects_cleared : ra.successes, na = cleared ? ra.objects_placed : ra.attempts;
          const int kb = cleared ? rb.objects_cleared : rb.successes, nb = cleared ? rb.objects_placed : rb.attempts;
          PairwiseTest test;
          test.metric = metric;
          test.a = a;
          test.b = b;
          test.rate_a = double(ka) / na;
          test.rate_b = double(kb) / nb;
          test.z = twoProportionZ(ka, na, kb, nb);
          test.p = twoProportionPValue(ka, na, kb, nb);
          family.push_back(test);
        }
      std::vector<double> p;
      for (const PairwiseTest& test : family) p.push_back(test.p);
      const std::vector<double> adjusted = holmAdjust(p);
      for (std::size_t i = 0; i < family.size(); ++i) {
        family[i].p_holm = adjusted[i];
        family[i].significant = adjusted[i] < o.alpha;
        t.tests.push_back(family[i]);
      }
    }
  }
  return tables;
}

std::string comparisonMarkdown(const std::vector<ProtocolTable>& tables, const CompareOptions& o) {
  std::ostringstream m;
  m << "# Grasp success by detector and protocol\n\n" << methodSentence(o) << "\n";
  for (const ProtocolTable& t : tables) {
    m << "\n## " << protocolTitle(t) << "\n\n";
    m << "| detector | " << (t.clutter ? "rounds | attempts" : "trials") << " | success rate | 95% interval | "
      << (t.clutter ? "percent cleared | 95% interval | " : "") << "main failure reasons |\n";
    m << "|---|" << (t.clutter ? "---:|---:" : "---:") << "|---:|---|" << (t.clutter ? "---:|---|" : "") << "---|\n";
    for (const ComparedRun& r : t.runs) {
      const auto [slo, shi] = wilsonInterval(r.successes, r.attempts);
      const auto [clo, chi] = wilsonInterval(r.objects_cleared, r.objects_placed);
      m << "| " << cell(rowLabel(r)) << " | " << r.trials << (t.clutter ? " | " + std::to_string(r.attempts) : "")
        << " | " << percent(successRate(r)) << " (" << r.successes << "/" << r.attempts << ") | " << percent(slo)
        << " – " << percent(shi) << " | ";
      if (t.clutter)
        m << percent(clearedRate(r)) << " (" << r.objects_cleared << "/" << r.objects_placed << ") | " << percent(clo)
          << " – " << percent(chi) << " | ";
      m << cell(topReasons(r)) << " |\n";
    }
    for (const std::string& note : protocolNotes(t)) m << "\n" << note << "\n";
    if (t.tests.empty()) {
      m << "\nOne run: nothing to compare it with.\n";
      continue;
    }
    m << "\n| metric | A | B | rate A | rate B | z | p | p (Holm) | verdict "
         "|\n|---|---|---|---:|---:|---:|---:|---:|---|\n";
    for (const PairwiseTest& test : t.tests)
      m << "| " << test.metric << " | " << cell(t.runs[test.a].label) << " | " << cell(t.runs[test.b].label) << " | "
        << percent(test.rate_a) << " | " << percent(test.rate_b) << " | " << num(test.z, 2) << " | " << pValue(test.p)
        << " | " << pValue(test.p_holm) << " | " << cell(verdict(test, t)) << " |\n";
  }
  m << "\nRuns:\n\n";
  for (const ProtocolTable& t : tables)
    for (const ComparedRun& r : t.runs)
      m << "- " << r.scene_name << " / " << r.label << ": `" << r.dir << "` (seed " << r.seed << ", scene hash "
        << r.scene_hash << ")\n";
  return m.str();
}

std::string comparisonHtml(const std::vector<ProtocolTable>& tables, const CompareOptions& o) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>graspbench "
       "comparison</title>\n<style>\n"
       "body{font-family:sans-serif;margin:1.5em;color:#222;max-width:1100px}table{border-collapse:collapse;margin:0."
       "6em 0}"
       "td,th{padding:3px 10px;border-bottom:1px solid "
       "#ddd;text-align:left}td.n{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}"
       "tr.sig td{background:#eef6ee}.note{color:#555;font-size:13px}.method{font-size:13px;color:#444;max-width:900px}"
       "h2{margin-top:1.6em;border-top:1px solid #ccc;padding-top:0.8em}\n</style></head><body>\n"
       "<h1>Grasp success by detector and protocol</h1>\n<p class=\"method\">"
    << htmlEscape(methodSentence(o)) << "</p>\n";
  for (const ProtocolTable& t : tables) {
    h << "<h2>" << htmlEscape(protocolTitle(t)) << "</h2>\n<table>\n<tr><th>detector</th>"
      << (t.clutter ? "<th>rounds</th><th>attempts</th>" : "<th>trials</th>")
      << "<th>success rate</th><th>95% interval</th>"
      << (t.clutter ? "<th>percent cleared</th><th>95% interval</th>" : "") << "<th>main failure reasons</th></tr>\n";
    for (const ComparedRun& r : t.runs) {
      const auto [slo, shi] = wilsonInterval(r.successes, r.attempts);
      const auto [clo, chi] = wilsonInterval(r.objects_cleared, r.objects_placed);
      h << "<tr><td>" << htmlEscape(rowLabel(r)) << "</td><td class=\"n\">" << r.trials << "</td>"
        << (t.clutter ? "<td class=\"n\">" + std::to_string(r.attempts) + "</td>" : "") << "<td class=\"n\">"
        << percent(successRate(r)) << " (" << r.successes << "/" << r.attempts << ")</td><td class=\"n\">"
        << percent(slo) << " – " << percent(shi) << "</td>";
      if (t.clutter)
        h << "<td class=\"n\">" << percent(clearedRate(r)) << " (" << r.objects_cleared << "/" << r.objects_placed
          << ")</td><td class=\"n\">" << percent(clo) << " – " << percent(chi) << "</td>";
      h << "<td>" << htmlEscape(topReasons(r)) << "</td></tr>\n";
    }
    h << "</table>\n";
    for (const std::string& note : protocolNotes(t)) h << "<p class=\"note\">" << htmlEscape(note) << "</p>\n";
    h << "<h3>Success rate</h3>\n" << barChart(t, kSuccessRate);
    if (t.clutter) h << "<h3>Percent cleared</h3>\n" << barChart(t, kPercentCleared);
    if (t.tests.empty()) {
      h << "<p class=\"note\">One run: nothing to compare it with.</p>\n";
      continue;
    }
    h << "<h3>Pairwise tests</h3>\n<table>\n<tr><th>metric</th><th>A</th><th>B</th><th>rate A</th><th>rate "
         "B</th><th>z</th><th>p</th>"
         "<th>p (Holm)</th><th>verdict</th></tr>\n";
    for (const PairwiseTest& test : t.tests)
      h << "<tr" << (test.significant ? " class=\"sig\"" : "") << "><td>" << htmlEscape(test.metric) << "</td><td>"
        << htmlEscape(t.runs[test.a].label) << "</td><td>" << htmlEscape(t.runs[test.b].label)
        << "</td><td class=\"n\">" << percent(test.rate_a) << "</td><td class=\"n\">" << percent(test.rate_b)
        << "</td><td class=\"n\">" << num(test.z, 2) << "</td><td class=\"n\">" << htmlEscape(pValue(test.p))
        << "</td><td class=\"n\">" << htmlEscape(pValue(test.p_holm)) << "</td><td>" << htmlEscape(verdict(test, t))
        << "</td></tr>\n";
    h << "</table>\n";
  }
  h << "<h2>Runs</h2>\n<table>\n<tr><th>scene</th><th>detector</th><th>folder</th><th>seed</th><th>scene "
       "hash</th></tr>\n";
  for (const ProtocolTable& t : tables)
    for (const ComparedRun& r : t.runs)
      h << "<tr><td>" << htmlEscape(r.scene_name) << "</td><td>" << htmlEscape(r.label) << "</td><td>"
        << htmlEscape(r.dir) << "</td><td class=\"n\">" << r.seed << "</td><td>" << htmlEscape(r.scene_hash)
        << "</td></tr>\n";
  h << "</table>\n</body></html>\n";
  return h.str();
}

json comparisonJson(const std::vector<ProtocolTable>& tables, const CompareOptions& o) {
  json protocols = json::array();
  for (const ProtocolTable& t : tables) {
    json runs = json::array(), tests = json::array();
    for (const ComparedRun& r : t.runs) {
      const auto [slo, shi] = wilsonInterval(r.successes, r.attempts);
      const auto [clo, chi] = wilsonInterval(r.objects_cleared, r.objects_placed);
      runs.push_back({{"label", r.label},
                      {"dir", r.dir},
                      {"detector", r.detector},
                      {"model", r.model},
                      {"ground_truth", r.ground_truth},
                      {"seed", r.seed},
                      {"trials", r.trials},
                      {"attempts", r.attempts},
                      {"successes", r.successes},
                      {"success_rate", successRate(r)},
                      {"success_wilson95", {slo, shi}},
                      {"objects_placed", r.objects_placed},
                      {"objects_cleared", r.objects_cleared},
                      {"percent_cleared", 100 * clearedRate(r)},
                      {"cleared_wilson95", {clo, chi}},
                      {"reasons", r.reasons}});
    }
    for (const PairwiseTest& test : t.tests)
      tests.push_back({{"metric", test.metric},
                       {"a", t.runs[test.a].label},
                       {"b", t.runs[test.b].label},
                       {"rate_a", test.rate_a},
                       {"rate_b", test.rate_b},
                       {"z", test.z},
                       {"p", test.p},
                       {"p_holm", test.p_holm},
                       {"significant", test.significant},
                       {"verdict", verdict(test, t)}});
    json protocol = {{"scene", t.scene_name},
                     {"scene_hash", t.scene_hash},
                     {"clutter", t.clutter},
                     {"runs", runs},
                     {"tests", tests}};
    if (t.shake) protocol["shake"] = true;
    protocols.push_back(std::move(protocol));
  }
  return {{"alpha", o.alpha}, {"method", methodSentence(o)}, {"protocols", protocols}};
}

}  // namespace graspbench::trials
