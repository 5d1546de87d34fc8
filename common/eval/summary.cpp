#include "common/eval/summary.hpp"

#include <cmath>
#include <cstdio>

#include "common/model_client/call_counters.hpp"

namespace travel {

namespace {

double mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// Population standard deviation, as numpy's std.
double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size()));
}

MetricSummary summarize_group(const std::vector<const EpisodeResult*>& group, int repeats, double success_ndtw) {
  MetricSummary m;
  m.episodes = static_cast<int>(group.size());
  if (group.empty()) return m;
  std::vector<double> ndtw_per_repeat(repeats, 0.0), accuracy_per_repeat(repeats, 0.0);
  double samples = 0.0;
  for (const EpisodeResult* r : group) {
    m.hypothesis_accuracy += r->any_hypothesis_close;
    m.unreachable += !r->reference_on_map;
    for (int k = 0; k < repeats; ++k) {
      const auto& pm = r->repeat_metrics.at(k);
      ndtw_per_repeat[k] += pm.ndtw;
      accuracy_per_repeat[k] += pm.ndtw > success_ndtw;
      m.sr += pm.sr;
      m.spl += pm.spl;
      m.ne += pm.ne;
      m.osr += pm.osr;
      m.sdtw += pm.sdtw;
      m.cls += pm.cls;
      m.tl += pm.tl;
      m.exact_goal += pm.exact_goal;
      m.object_goal = m.object_goal || pm.object_goal;
      m.rgs += pm.rgs;
      m.rgspl += pm.rgspl;
      samples += 1.0;
    }
  }
  const double n = static_cast<double>(group.size());
  for (int k = 0; k < repeats; ++k) {
    ndtw_per_repeat[k] /= n;
    accuracy_per_repeat[k] /= n;
  }
  m.hypothesis_accuracy /= n;
  m.ndtw = mean(ndtw_per_repeat);
  m.ndtw_std = stddev(ndtw_per_repeat);
  m.accuracy = mean(accuracy_per_repeat);
  m.accuracy_std = stddev(accuracy_per_repeat);
  for (double* f : {&m.sr, &m.spl, &m.ne, &m.osr, &m.sdtw, &m.cls, &m.tl, &m.exact_goal, &m.rgs, &m.rgspl})
    *f /= samples;
  return m;
}

nlohmann::json metric_json(const MetricSummary& m) {
  nlohmann::json j = {{"episodes", m.episodes},
          {"unreachable_on_map", m.unreachable},
          {"hypothesis_accuracy", m.hypothesis_accuracy},
          {"ndtw", m.ndtw},
          {"ndtw_std", m.ndtw_std},
          {"accuracy", m.accuracy},
          {"accuracy_std", m.accuracy_std},
          {"sr", m.sr},
          {"spl", m.spl},
          {"ne", m.ne},
          {"osr", m.osr},
          {"sdtw", m.sdtw},
          {"cls", m.cls},
          {"tl", m.tl},
          {"exact_goal", m.exact_goal}};
  if (m.object_goal) {
    j["rgs"] = m.rgs;
    j["rgspl"] = m.rgspl;
  }
  return j;
}

void add_usage(UsageSummary& u, const EpisodeResult& r) {
  ++u.episodes;
  u.landmark_fallbacks += r.usage.landmark_fallback();
  u.grounding_cells_naive += r.grounding_cells_naive();
  u.grounding_nodes += r.grounding_nodes();
  u.grounding_calls += r.grounding_calls();
  u.model += r.usage;
}

nlohmann::json usage_json(const UsageSummary& u) {
  nlohmann::json j = model::to_json(u.model.total());
  j["episodes"] = u.episodes;
  j["landmark_fallbacks"] = u.landmark_fallbacks;
  j["grounding_cells_naive"] = u.grounding_cells_naive;
  j["grounding_nodes"] = u.grounding_nodes;
  j["grounding_calls"] = u.grounding_calls;
  j["stages"] = nlohmann::json::object();
  for (const auto& [stage, counts] : u.model.stages) j["stages"][stage] = model::to_json(counts);
  return j;
}

void add_grounding_counts(nlohmann::json& j, const UsageSummary& u) {
  j["grounding_cells_naive"] = u.grounding_cells_naive;
  j["grounding_calls"] = u.grounding_calls;
}

std::string format(const char* pattern, double a, double b = 0.0) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, a, b);
  return buffer;
}

std::string table_row(const std::string& name, const MetricSummary& m) {
  return "| " + name + " | " + std::to_string(m.episodes) + " | " + format("%.1f", 100 * m.hypothesis_accuracy) +
         " | " + format("%.1f ± %.1f", 100 * m.ndtw, 100 * m.ndtw_std) + " | " +
         format("%.1f ± %.1f", 100 * m.accuracy, 100 * m.accuracy_std) + " | " + std::to_string(m.unreachable) +
         " |\n";
}

std::string r2r_row(const std::string& name, const MetricSummary& m) {
  return "| " + name + " | " + format("%.2f", m.ne) + " | " + format("%.1f", 100 * m.sr) + " | " +
         format("%.1f", 100 * m.osr) + " | " + format("%.1f", 100 * m.spl) + " | " + format("%.1f", 100 * m.ndtw) +
         " | " + format("%.1f", 100 * m.sdtw) + " | " + format("%.1f", 100 * m.cls) + " | " + format("%.2f", m.tl) +
         " |\n";
}

std::string reverie_row(const std::string& name, const MetricSummary& m) {
  return "| " + name + " | " + format("%.1f", 100 * m.sr) + " | " + format("%.1f", 100 * m.osr) + " | " +
         format("%.1f", 100 * m.spl) + " | " + format("%.1f", 100 * m.rgs) + " | " + format("%.1f", 100 * m.rgspl) +
         " | " + format("%.2f", m.ne) + " | " + format("%.1f", 100 * m.ndtw) + " | " + format("%.1f", 100 * m.sdtw) +
         " | " + format("%.2f", m.tl) + " |\n";
}

std::string usage_row(const std::string& name, const UsageSummary& u) {
  const auto total = u.model.total();
  const std::string ratio =
      u.grounding_calls > 0 ? format("%.2f", static_cast<double>(u.grounding_cells_naive) / u.grounding_calls) : "-";
  return "| " + name + " | " + std::to_string(u.episodes) + " | " + std::to_string(u.grounding_cells_naive) + " | " +
         std::to_string(u.grounding_calls) + " | " + ratio + " | " + std::to_string(total.calls) + " | " +
         std::to_string(total.cache_hits) + " | " + std::to_string(total.prompt_tokens) + " | " +
         std::to_string(total.completion_tokens) + " | " + std::to_string(u.landmark_fallbacks) + " | " +
         format("%.4f", static_cast<double>(total.cost_nano_usd) * 1e-9) + " |\n";
}

}  // namespace

Summary summarize(const std::vector<EpisodeResult>& results, int repeats, double success_ndtw) {
  Summary s;
  s.episodes = static_cast<int>(results.size());
  s.repeats = repeats;
  std::vector<const EpisodeResult*> all, completed;
  std::map<std::string, std::vector<const EpisodeResult*>> by_scan;
  for (const auto& r : results) {
    add_usage(s.usage, r);
    add_usage(s.usage_per_scan[r.episode.scan], r);
    if (!r.ok()) ++s.errors;
    if (!r.episode.has_reference) {
      ++s.unscored;
      ++s.reference_free;
      continue;
    }
    if (r.repeat_metrics.empty()) {
      s.unscored += !r.ok();
      continue;
    }
    all.push_back(&r);
    if (r.ok()) completed.push_back(&r);
    by_scan[r.episode.scan].push_back(&r);
  }
  s.overall = summarize_group(all, repeats, success_ndtw);
  s.overall_completed = summarize_group(completed, repeats, success_ndtw);
  for (const auto& [scan, group] : by_scan) s.per_scan[scan] = summarize_group(group, repeats, success_ndtw);
  return s;
}

nlohmann::json summary_to_json(const Summary& s) {
  nlohmann::json j;
  j["episodes"] = s.episodes;
  j["errors"] = s.errors;
  j["completed"] = s.episodes - s.errors;
  if (s.unscored > 0) j["unscored"] = s.unscored;
  if (s.reference_free > 0) j["reference_free"] = s.reference_free;
  j["repeats"] = s.repeats;
  if (s.overall.object_goal) j["task"] = "reverie";
  j["overall"] = metric_json(s.overall);
  j["overall_completed"] = metric_json(s.overall_completed);
  add_grounding_counts(j["overall"], s.usage);
  j["per_scan"] = nlohmann::json::object();
  for (const auto& [scan, m] : s.per_scan) {
    j["per_scan"][scan] = metric_json(m);
    if (const auto it = s.usage_per_scan.find(scan); it != s.usage_per_scan.end())
      add_grounding_counts(j["per_scan"][scan], it->second);
  }
  j["observations_missing"] = s.observations_missing;
  if (const auto& p = s.retrieval_precision)
    j["retrieval_precision_at_10"] = {{"pairs", p->pairs}, {"near_goal", p->near_goal}, {"by_name", p->by_name}};
  j["usage"] = usage_json(s.usage);
  j["usage"]["per_scan"] = nlohmann::json::object();
  for (const auto& [scan, u] : s.usage_per_scan) j["usage"]["per_scan"][scan] = usage_json(u);
  return j;
}

std::string summary_to_markdown(const Summary& s) {
  std::string md = "# TRAVEL evaluation\n\n";
  if (s.errors > 0) md += "**" + failures_line(s) + "**\n\n";
  if (!s.observations_missing.empty()) md += "**Observations missing: " + observations_missing_line(s.observations_missing) + ".**\n\n";
  md += std::to_string(s.episodes) + " episodes submitted, " + std::to_string(s.errors) + " errors, " +
        std::to_string(s.repeats) + " tie-break repeats (mean ± std over repeats).\n\n";
  if (s.reference_free > 0)
    md += std::to_string(s.reference_free) + " episodes have no reference path: navigated, in no metric below.\n\n";
  md += "## Table 2 layout (percent)\n\n";
  md += "| scan | episodes | hypothesis accuracy | nDTW | accuracy (nDTW > 0.87) | unreachable on map |\n";
  md += "|---|---|---|---|---|---|\n";
  for (const auto& [scan, m] : s.per_scan) md += table_row(scan, m);
  md += table_row("**average**", s.overall);
  if (const auto& p = s.retrieval_precision) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "\nLast-landmark retrieval (Table 1): Precision@10 %.1f %% within 3 m of the goal, %.1f %% by object "
                  "name, over %d (scan, last landmark) pairs.\n",
                  100 * p->near_goal, 100 * p->by_name, p->pairs);
    md += line;
  }
  if (s.overall.object_goal) {
    md += "\n## REVERIE metrics (percent; success: the target object visible from the stop)\n\n";
    md += "| scan | SR | OSR | SPL | RGS | RGSPL | NE (m) | nDTW | SDTW | TL (m) |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& [scan, m] : s.per_scan) md += reverie_row(scan, m);
    md += reverie_row("**overall**", s.overall);
    if (s.errors > 0) md += reverie_row("completed episodes only", s.overall_completed);
  }
  md += "\n## Standard R2R metrics\n\n";
  md += "| scan | NE (m) | SR | OSR | SPL | nDTW | SDTW | CLS | TL (m) |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [scan, m] : s.per_scan) md += r2r_row(scan, m);
  md += r2r_row("**overall**", s.overall);
  if (s.errors > 0) md += r2r_row("completed episodes only", s.overall_completed);
  md += "\n## Model calls\n\n";
  md += "Grounding cells the paper's procedure asks for (hypotheses' path nodes x landmarks) against the grounding "
        "calls made (cache hits excluded; with the embedded grounder, one per node grounded), then every model call "
        "of the run, errors included.\n\n";
  md += "| scan | episodes | grounding cells (naive) | grounding calls | naive / calls | model calls | cache hits | "
        "prompt tokens | completion tokens | landmark fallbacks | cost (USD) |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [scan, u] : s.usage_per_scan) md += usage_row(scan, u);
  md += usage_row("**overall**", s.usage);
  return md;
}

std::string observations_missing_line(const std::map<std::string, std::vector<std::string>>& missing) {
  std::string line;
  for (const auto& [scan, gaps] : missing) {
    if (gaps.empty()) continue;
    line += (line.empty() ? "scan " : "; scan ") + scan + " lacks ";
    for (size_t i = 0; i < gaps.size(); ++i) line += (i ? " and " : "") + gaps[i];
  }
  return line;
}

std::string failures_line(const Summary& s) {
  return failures_line(s.errors, s.episodes, s.unscored - s.reference_free, s.overall.sr, s.overall_completed.sr);
}

std::string failures_line(int errors, int episodes, int unscored, double sr, double sr_completed) {
  std::string line = std::to_string(errors) + " of " + std::to_string(episodes) +
                     " episodes failed; they count as the agent that never moved";
  if (unscored > 0) line += " (" + std::to_string(unscored) + " could not be scored at all)";
  char rates[96];
  std::snprintf(rates, sizeof rates, "; SR %.1f over all, %.1f over the %d completed", 100 * sr, 100 * sr_completed,
                episodes - errors);
  return line + rates;
}

}  // namespace travel
