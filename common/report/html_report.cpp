#include "common/report/html_report.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

#include "common/eval/observations_missing.hpp"
#include "common/eval/summary.hpp"
#include "common/report/html_escape.hpp"

namespace travel::report {

namespace {

std::string fmt(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

double number(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : 0.0;
}

std::string percent(const nlohmann::json& m, const char* key) { return fmt("%.1f", 100 * number(m, key)); }

std::string percent_std(const nlohmann::json& m, const char* key, const char* std_key) {
  return percent(m, key) + " &plusmn; " + percent(m, std_key);
}

std::string cell(const std::string& html, const char* cls = nullptr) {
  return cls ? std::string("<td class=\"") + cls + "\">" + html + "</td>" : "<td>" + html + "</td>";
}

std::string scan_link(const std::string& scan) {
  return "<a href=\"#episodes\" class=\"scan-filter\" data-scan=\"" + html_escape(scan) + "\">" + html_escape(scan) +
         "</a>";
}

const char* kStyle = R"CSS(
.failed-banner{background:#fde8e8;border:1px solid #e0a0a0;padding:.5em .8em;border-radius:4px}
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:24px;color:#222;background:#fff}
h1{font-size:1.5em;margin-bottom:4px}h2{font-size:1.2em;margin-top:28px;border-bottom:1px solid #ddd;padding-bottom:4px}
.meta{color:#555;font-size:.9em}.meta code{background:#f3f3f3;padding:0 3px}
table{border-collapse:collapse;font-size:.9em}th,td{border:1px solid #ddd;padding:4px 8px;vertical-align:top}
th{background:#f5f5f5;text-align:left}td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
tr.total td{font-weight:bold;background:#fafafa}
#episodes-table th.sortable{cursor:pointer;user-select:none}#episodes-table th.sortable:after{content:" \2195";color:#aaa}
#episodes-table td.instruction{max-width:340px}
.outcome-success{color:#1a7f37;font-weight:bold}.outcome-failure{color:#c0392b;font-weight:bold}.outcome-error{color:#8e44ad;font-weight:bold}
.controls{margin:8px 0 12px}.controls label{margin-right:14px}
table.grounding td,table.grounding th{padding:1px 4px;font-size:.8em;border-color:#eee}
.lm{display:inline-block;background:#f1e6f0;border-radius:3px;padding:0 4px;margin:1px}
.goals{font-size:.8em;color:#444;white-space:nowrap}.error{color:#8e44ad}.note{color:#666;font-size:.85em}.lacks{color:#b03a2e;font-size:.85em}
img.plot{width:420px;max-width:420px;border:1px solid #ddd}
)CSS";

// Sorting by a column's data-* value, and filtering by scan, outcome and free text; the count
// of plots that loaded is written into #plots-loaded (a headless browser test reads it).
const char* kScript = R"JS(
(function(){
  var table=document.getElementById('episodes-table'), body=table.tBodies[0];
  var rows=Array.prototype.slice.call(body.rows);
  var scan=document.getElementById('filter-scan'), outcome=document.getElementById('filter-outcome'),
      text=document.getElementById('filter-text'), shown=document.getElementById('shown-count');
  function apply(){
    var s=scan.value, o=outcome.value, t=text.value.toLowerCase(), n=0;
    rows.forEach(function(r){
      var ok=(!s||r.dataset.scan===s)&&(!o||r.dataset.outcome===o)&&(!t||r.textContent.toLowerCase().indexOf(t)>=0);
      r.style.display=ok?'':'none'; if(ok)n++;
    });
    shown.textContent=n;
  }
  [scan,outcome].forEach(function(e){e.addEventListener('change',apply);});
  text.addEventListener('input',apply);
  Array.prototype.forEach.call(document.querySelectorAll('a.scan-filter'),function(a){
    a.addEventListener('click',function(){scan.value=a.dataset.scan;apply();});
  });
  var direction={};
  Array.prototype.forEach.call(table.tHead.querySelectorAll('th.sortable'),function(th){
    th.addEventListener('click',function(){
      var key=th.dataset.key, numeric=th.dataset.type==='number', d=direction[key]=-(direction[key]||-1);
      rows.sort(function(a,b){
        var x=a.dataset[key], y=b.dataset[key];
        if(numeric){x=parseFloat(x);y=parseFloat(y);if(isNaN(x))x=-1;if(isNaN(y))y=-1;return d*(x-y);}
        return d*x.localeCompare(y,undefined,{numeric:true});
      });
      rows.forEach(function(r){body.appendChild(r);});
    });
  });
  apply();
  window.addEventListener('load',function(){
    var images=document.querySelectorAll('img.plot'), loaded=0;
    Array.prototype.forEach.call(images,function(i){if(i.complete&&i.naturalWidth>0)loaded++;});
    document.getElementById('plots-loaded').textContent=loaded;
    document.getElementById('plots-total').textContent=images.length;
  });
})();
)JS";

std::string summary_tables(const nlohmann::json& summary) {
  const nlohmann::json per_scan = summary.value("per_scan", nlohmann::json::object());
  const nlohmann::json overall = summary.value("overall", nlohmann::json::object());
  std::string h;
  h += "<h2 id=\"table2\">Table 2 layout (percent)</h2>\n<table id=\"table2-table\"><thead><tr><th>scan</th><th>episodes</th>"
       "<th>hypothesis accuracy</th><th>nDTW</th><th>accuracy (nDTW &gt; 0.87)</th><th>unreachable on map</th></tr></thead><tbody>\n";
  auto table2_row = [](const std::string& name_html, const nlohmann::json& m, bool total) {
    return std::string(total ? "<tr class=\"total\">" : "<tr>") + cell(name_html) +
           cell(std::to_string(static_cast<int>(number(m, "episodes"))), "num") +
           cell(percent(m, "hypothesis_accuracy"), "num") + cell(percent_std(m, "ndtw", "ndtw_std"), "num") +
           cell(percent_std(m, "accuracy", "accuracy_std"), "num") +
           cell(std::to_string(static_cast<int>(number(m, "unreachable_on_map"))), "num") + "</tr>\n";
  };
  const nlohmann::json missing = summary.value("observations_missing", nlohmann::json::object());
  for (const auto& [scan, m] : per_scan.items()) {
    std::string name = scan_link(scan);
    if (const auto gaps = missing.find(scan); gaps != missing.end() && gaps->is_array()) {
      std::string lacks;
      for (const auto& gap : *gaps) lacks += (lacks.empty() ? "" : ", ") + gap.get<std::string>();
      name += " <span class=\"lacks\">lacks " + html_escape(lacks) + "</span>";
    }
    h += table2_row(name, m, false);
  }
  h += table2_row("average", overall, true);
  h += "</tbody></table>\n";
  h += "<h2 id=\"r2r\">Standard R2R metrics</h2>\n<table id=\"r2r-table\"><thead><tr><th>scan</th><th>NE (m)</th><th>SR</th>"
       "<th>OSR</th><th>SPL</th><th>nDTW</th><th>SDTW</th><th>CLS</th><th>TL (m)</th></tr></thead><tbody>\n";
  auto r2r_row = [](const std::string& name_html, const nlohmann::json& m, bool total) {
    return std::string(total ? "<tr class=\"total\">" : "<tr>") + cell(name_html) + cell(fmt("%.2f", number(m, "ne")), "num") +
           cell(percent(m, "sr"), "num") + cell(percent(m, "osr"), "num") + cell(percent(m, "spl"), "num") +
           cell(percent(m, "ndtw"), "num") + cell(percent(m, "sdtw"), "num") + cell(percent(m, "cls"), "num") +
           cell(fmt("%.2f", number(m, "tl")), "num") + "</tr>\n";
  };
  for (const auto& [scan, m] : per_scan.items()) h += r2r_row(scan_link(scan), m, false);
  h += r2r_row("overall", overall, true);
  h += "</tbody></table>\n";
  return h;
}

std::string outcome_table(const std::vector<EpisodeRecord>& episodes) {
  std::map<std::string, std::map<std::string, int>> counts;
  for (const auto& e : episodes) ++counts[e.scan][e.outcome()];
  std::string h = "<h2 id=\"outcomes\">Outcomes per scan</h2>\n<table id=\"outcomes-table\"><thead><tr><th>scan</th>"
                  "<th>episodes</th><th>success (SR 1)</th><th>failure (SR 0)</th><th>error</th></tr></thead><tbody>\n";
  std::map<std::string, int> total;
  for (const auto& [scan, c] : counts) {
    int n = 0;
    for (const auto& [outcome, k] : c) n += k, total[outcome] += k;
    h += "<tr>" + cell(scan_link(scan)) + cell(std::to_string(n), "num") + cell(std::to_string(c.count("success") ? c.at("success") : 0), "num") +
         cell(std::to_string(c.count("failure") ? c.at("failure") : 0), "num") +
         cell(std::to_string(c.count("error") ? c.at("error") : 0), "num") + "</tr>\n";
  }
  h += "<tr class=\"total\">" + cell("all") + cell(std::to_string(episodes.size()), "num") +
       cell(std::to_string(total["success"]), "num") + cell(std::to_string(total["failure"]), "num") +
       cell(std::to_string(total["error"]), "num") + "</tr>\n</tbody></table>\n";
  return h;
}

std::string grounding_table(const EpisodeRecord& e) {
  const auto* matrix = e.chosen_grounding();
  if (!matrix || e.chosen >= static_cast<int>(e.hypotheses.size())) return "<span class=\"note\">none chosen</span>";
  const Path& path = e.hypotheses[e.chosen];
  std::string h = "<table class=\"grounding\"><tr><th></th>";
  for (size_t k = 0; k < path.size(); ++k)
    h += "<th title=\"" + html_escape(path[k]) + "\">" + std::to_string(k) + "</th>";
  h += "</tr>";
  for (size_t l = 0; l < matrix->size(); ++l) {
    const std::string name = l < e.landmarks.size() ? e.landmarks[l] : "?";
    h += "<tr><th title=\"" + html_escape(name) + "\">L" + std::to_string(l + 1) + "</th>";
    for (size_t k = 0; k < path.size(); ++k) {
      const double v = k < (*matrix)[l].size() ? (*matrix)[l][k] : 0.0;
      h += "<td style=\"background:rgba(170,40,150," + fmt("%.2f", std::clamp(v, 0.0, 1.0) * 0.6) + ")\">" +
           fmt("%.2f", v) + "</td>";
    }
    h += "</tr>";
  }
  return h + "</table><span class=\"note\">chosen hypothesis " + std::to_string(e.chosen) +
         ": landmarks &times; its path nodes (hover for ids)</span>";
}

std::string episode_row(const EpisodeRecord& e, const HtmlReportInput& input, int index) {
  const std::string outcome = e.outcome();
  std::string h = "<tr data-id=\"" + html_escape(e.id) + "\" data-scan=\"" + html_escape(e.scan) + "\" data-outcome=\"" +
                  outcome + "\" data-ndtw=\"" + (e.ndtw ? fmt("%.6f", *e.ndtw) : "") + "\" data-sr=\"" +
                  (e.sr ? fmt("%.0f", *e.sr) : "") + "\">";
  h += cell("<a id=\"ep-" + html_escape(e.id) + "\"></a>" + html_escape(e.id));
  h += cell(html_escape(e.scan));
  h += cell(outcome, ("outcome-" + outcome).c_str());
  h += cell(e.ndtw ? fmt("%.3f", *e.ndtw) : "&ndash;", "num");
  h += cell(e.sr ? fmt("%.0f", *e.sr) : "&ndash;", "num");
  std::string text = html_escape(e.instruction);
  if (!e.error.empty()) text += "<div class=\"error\">error: " + html_escape(e.error) + "</div>";
  if (!e.note.empty()) text += "<div class=\"note\">note: " + html_escape(e.note) + "</div>";
  h += cell(text, "instruction");
  std::string landmarks;
  for (size_t l = 0; l < e.landmarks.size(); ++l)
    landmarks += "<span class=\"lm\">L" + std::to_string(l + 1) + " " + html_escape(e.landmarks[l]) + "</span> ";
  if (e.object_goal)
    landmarks += "<div class=\"goals\">target: " + html_escape(e.target.empty() ? "none read" : e.target) +
                 "<br>pointed at object " + (e.pointed_object >= 0 ? std::to_string(e.pointed_object) : "none") +
                 (e.pointed_object == e.target_object ? " (the target)" : ", the target is " + std::to_string(e.target_object)) +
                 "</div>";
  std::string goals = "<div class=\"goals\">retrieved:";
  for (size_t g = 0; g < e.goals.size() && g < 5; ++g)
    // Matterport viewpoint ids are 32 hex digits: the first 8 shown, the whole id on hover.
    goals += "<br><span title=\"" + html_escape(e.goals[g].first) + "\">" +
             html_escape(e.goals[g].first.size() > 12 ? e.goals[g].first.substr(0, 8) + "\u2026" : e.goals[g].first) +
             "</span> " + fmt("%.3f", e.goals[g].second);
  if (e.goals.size() > 5) goals += "<br>&hellip; " + std::to_string(e.goals.size() - 5) + " more";
  h += cell((landmarks.empty() ? "<span class=\"note\">none</span>" : landmarks) + goals + "</div>");
  h += cell(grounding_table(e));
  if (const auto it = input.plots.find(e.id); it != input.plots.end()) {
    const std::string src = html_escape(it->second);
    // The first plots load at once; the rest when scrolled to.
    h += cell("<a href=\"" + src + "\"><img class=\"plot\" src=\"" + src + "\" alt=\"bird's-eye view of episode " +
              html_escape(e.id) + "\"" + (index < 12 ? "" : " loading=\"lazy\"") + "></a>");
  } else {
    h += cell("<span class=\"note\">no plot" + (input.plots_note.empty() ? "" : " (" + html_escape(input.plots_note) + ")") +
              "</span>");
  }
  return h + "</tr>\n";
}

}  // namespace

std::string render_html_report(const HtmlReportInput& input) {
  const nlohmann::json& s = input.summary;
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>TRAVEL report: " +
                  html_escape(input.run) + "</title>\n<style>" + kStyle + "</style></head><body>\n";
  h += "<h1>TRAVEL report</h1>\n<div class=\"meta\">run <code>" + html_escape(input.run) + "</code>";
  for (const char* key : {"split", "map", "mode", "hypotheses", "ranking", "top_k", "seed"})
    if (s.contains(key)) h += " &middot; " + std::string(key) + " <code>" + html_escape(s[key].is_string() ? s[key].get<std::string>() : s[key].dump()) + "</code>";
  h += "<br>" + std::to_string(static_cast<int>(number(s, "episodes"))) + " episodes, " +
       std::to_string(static_cast<int>(number(s, "errors"))) + " errors, " +
       std::to_string(static_cast<int>(number(s, "repeats"))) + " tie-break repeats (mean &plusmn; std over repeats)";
  if (s.contains("wall_seconds")) h += ", " + fmt("%.1f", number(s, "wall_seconds")) + " s";
  h += "</div>\n";
  if (const int errors = static_cast<int>(number(s, "errors")); errors > 0) {
    const auto sr_of = [&s](const char* key) { return s.contains(key) ? number(s[key], "sr") : 0.0; };
    h += "<p class=\"failed-banner\"><strong>" + std::to_string(errors) + " of " +
         std::to_string(static_cast<int>(number(s, "episodes"))) +
         " episodes failed</strong>: the tables count them as the agent that never moved (SR " +
         fmt("%.1f", 100 * sr_of("overall")) + " over all, " + fmt("%.1f", 100 * sr_of("overall_completed")) +
         " over the completed ones).</p>\n";
  }
  if (const auto missing = s.value("observations_missing", ObservationsMissing{}); !missing.empty())
    h += "<p class=\"failed-banner\"><strong>Observations missing</strong>: " +
         html_escape(observations_missing_line(missing)) + ".</p>\n";
  h += summary_tables(s);
  h += outcome_table(input.episodes);

  std::vector<std::string> scans;
  for (const auto& e : input.episodes)
    if (std::find(scans.begin(), scans.end(), e.scan) == scans.end()) scans.push_back(e.scan);
  std::sort(scans.begin(), scans.end());
  h += "<h2 id=\"episodes\">Episodes</h2>\n<div class=\"controls\"><label>scan <select id=\"filter-scan\"><option value=\"\">all</option>";
  for (const auto& scan : scans) h += "<option value=\"" + html_escape(scan) + "\">" + html_escape(scan) + "</option>";
  h += "</select></label><label>outcome <select id=\"filter-outcome\"><option value=\"\">all</option>"
       "<option value=\"success\">success</option><option value=\"failure\">failure</option><option value=\"error\">error</option>"
       "</select></label><label>text <input id=\"filter-text\" type=\"search\" placeholder=\"instruction, landmark, id\"></label>"
       "showing <span id=\"shown-count\">" + std::to_string(input.episodes.size()) + "</span> of " +
       std::to_string(input.episodes.size()) + " &middot; plots loaded: <span id=\"plots-loaded\">0</span> of <span id=\"plots-total\">" +
       std::to_string(input.plots.size()) + "</span> &middot; click a header to sort</div>\n";
  h += "<table id=\"episodes-table\"><thead><tr><th class=\"sortable\" data-key=\"id\">id</th>"
       "<th class=\"sortable\" data-key=\"scan\">scan</th><th class=\"sortable\" data-key=\"outcome\">outcome</th>"
       "<th class=\"sortable\" data-key=\"ndtw\" data-type=\"number\">nDTW</th><th class=\"sortable\" data-key=\"sr\" data-type=\"number\">SR</th>"
       "<th>instruction</th><th>landmarks, goals</th><th>grounding</th><th>bird's-eye view</th></tr></thead><tbody>\n";
  int index = 0;
  for (const auto& e : input.episodes) h += episode_row(e, input, index++);
  h += "</tbody></table>\n<p class=\"note\">Outcome: success when the first repeat's SR is 1 (navigation error below 3 m), "
       "failure otherwise, error when the episode failed. Plots: ground truth green, chosen path orange, the other kept "
       "hypotheses faint violet, start black square, goal red ring, stop orange cross, Ln the chosen path's nodes where "
       "landmark n was grounded best.</p>\n";
  h += std::string("<script>") + kScript + "</script>\n</body></html>\n";
  return h;
}

}  // namespace travel::report
