#include "eval/report_files.h"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "eval/report_config.h"
#include "eval/report_csv.h"
#include "eval/report_diagnostics.h"
#include "eval/report_heatmap.h"
#include "eval/report_index.h"
#include "eval/report_profiles.h"
#include "eval/report_rows.h"
#include "eval/report_table.h"
#include "eval/statistics.h"
#include "results/results.pb.h"
#include "results/scoring.h"

namespace ctxrl::eval {
namespace {

using results::ContextSetName;
using results::PaperContextSets;

// The runs a table rests on, by (env, method, seed).
using RunKeys = std::set<std::tuple<std::string, std::string, int64_t>>;

std::function<bool(const RunSetup&)> In(const RunKeys& keys) {
  return [&keys](const RunSetup& run) { return keys.count({run.env, run.method, run.seed}) > 0; };
}

bool AnyRun(const RunSetup&) { return true; }  // Table 2 and the curves rest on every run

// The runs' setup line under a table's title (the IQM's, POI's and profiles' runs).
std::string IqmSetupLine(const Report& report) {
  RunKeys keys;
  for (const UsedRun& run : report.runs) {
    if (run.in_iqm_poi) keys.insert({run.env, run.method, run.seed});
  }
  return SetupLine(report.setup, In(keys));
}

std::string AerCsv(const std::vector<AerRow>& rows) {
  ReportTable table({"env", "method", "set", "mean", "std", "num_seeds"});
  for (const AerRow& r : rows) {
    table.AddRow(
        {r.env, r.method, r.set, CsvNumber(r.mean), CsvNumber(r.std), absl::StrCat(r.num_seeds)});
  }
  return table.Csv();
}

// Table 2: one table per set and "all", envs by methods, the best (within 99%) in bold, and the
// normalised mean over envs.
std::string AerMarkdown(const Report& report) {
  std::map<std::tuple<std::string, std::string, std::string>, const AerRow*> cells;
  for (const AerRow& row : report.aer) cells[{row.env, row.method, row.set}] = &row;
  std::string md =
      "# AER (paper Table 2)\n\n" + SetupLine(report.setup, AnyRun) +
      "\n\nMean ± std over seeds of each run's score (max of the last two "
      "evaluations). Bold: within 99% of the best in the row. *Norm. Mean*: mean over envs of "
      "the min-max normalised mean.\n";
  std::vector<std::string> sets;
  for (results::ContextSet set : PaperContextSets()) sets.push_back(ContextSetName(set));
  sets.push_back("all");
  for (const std::string& set : sets) {
    absl::StrAppend(&md, "\n## ", set, "\n\n");
    std::vector<std::string> header = {"Env"};
    header.insert(header.end(), report.methods.begin(), report.methods.end());
    ReportTable table(header);
    std::map<std::string, std::vector<double>> normalised;
    for (const std::string& env : report.envs) {
      double best = -std::numeric_limits<double>::infinity();
      for (const std::string& method : report.methods) {
        auto it = cells.find({env, method, set});
        if (it != cells.end()) best = std::max(best, it->second->mean);
      }
      std::vector<std::string> row = {env};
      for (const std::string& method : report.methods) {
        auto it = cells.find({env, method, set});
        if (it == cells.end()) {
          row.push_back("–");
          continue;
        }
        std::string cell = absl::StrFormat("%.1f ± %.1f", it->second->mean, it->second->std);
        if (it->second->mean >= 0.99 * best) cell = absl::StrCat("**", cell, "**");
        row.push_back(cell);
        normalised[method].push_back(Normalize(it->second->mean, *BoundsForEnv(env)));
      }
      table.AddRow(row);
    }
    std::vector<std::string> row = {"*Norm. Mean*"};
    double best = -std::numeric_limits<double>::infinity();
    for (const std::string& method : report.methods) {
      if (!normalised[method].empty()) best = std::max(best, MeanAndStd(normalised[method]).first);
    }
    for (const std::string& method : report.methods) {
      if (normalised[method].empty()) {
        row.push_back("–");
        continue;
      }
      const double mean = MeanAndStd(normalised[method]).first;
      std::string cell = absl::StrFormat("%.2f", mean);
      if (mean >= 0.99 * best) cell = absl::StrCat("**", cell, "**");
      row.push_back(cell);
    }
    table.AddRow(row);
    md += table.Markdown();
  }
  return md;
}

std::string IqmCsv(const std::vector<IqmRow>& rows) {
  ReportTable table({"set", "method", "iqm", "iqm_lower", "iqm_upper", "median", "mean",
                     "optimality_gap", "num_runs", "num_envs"});
  for (const IqmRow& r : rows) {
    table.AddRow({r.set, r.method, CsvNumber(r.iqm.point), CsvNumber(r.iqm.lower),
                  CsvNumber(r.iqm.upper), CsvNumber(r.median), CsvNumber(r.mean),
                  CsvNumber(r.optimality_gap), absl::StrCat(r.num_runs), absl::StrCat(r.num_envs)});
  }
  return table.Csv();
}

std::string IqmMarkdown(const Report& report) {
  ReportTable table(
      {"Set", "Method", "IQM", "95% CI", "Median", "Mean", "Optimality gap", "Runs × envs"});
  for (const IqmRow& r : report.iqm) {
    table.AddRow({r.set, r.method, absl::StrFormat("%.3f", r.iqm.point),
                  absl::StrFormat("[%.3f, %.3f]", r.iqm.lower, r.iqm.upper),
                  absl::StrFormat("%.3f", r.median), absl::StrFormat("%.3f", r.mean),
                  absl::StrFormat("%.3f", r.optimality_gap),
                  absl::StrCat(r.num_runs, " × ", r.num_envs)});
  }
  return "# IQM of normalised scores (paper Fig. 2)\n\n" + IqmSetupLine(report) +
         "\n\n95% stratified-bootstrap percentile CIs.\n\n" + table.Markdown();
}

std::string RunsCsv(const std::vector<UsedRun>& runs) {
  ReportTable table({"env", "method", "seed", "score_train", "score_eval_in", "score_eval_out",
                     "table2_and_curves", "iqm_and_poi", "representation"});
  for (const UsedRun& r : runs) {
    table.AddRow({r.env, r.method, absl::StrCat(r.seed), CsvNumber(r.score_train),
                  CsvNumber(r.score_eval_in), CsvNumber(r.score_eval_out), "1",
                  r.in_iqm_poi ? "1" : "0", r.in_representation ? "1" : "0"});
  }
  return table.Csv();
}

std::string PoiCsv(const std::vector<PoiRow>& rows) {
  ReportTable table({"set", "method_x", "method_y", "poi", "poi_lower", "poi_upper"});
  for (const PoiRow& r : rows) {
    table.AddRow({r.set, r.method_x, r.method_y, CsvNumber(r.poi.point), CsvNumber(r.poi.lower),
                  CsvNumber(r.poi.upper)});
  }
  return table.Csv();
}

// One table per set: P(row > column), "–" on the diagonal and for pairs without an interval.
std::string PoiMarkdown(const Report& report) {
  std::map<std::tuple<std::string, std::string, std::string>, const PoiRow*> cells;
  for (const PoiRow& r : report.poi) cells[{r.set, r.method_x, r.method_y}] = &r;
  std::string md = "# Probability of improvement P(row > column)\n\n" + IqmSetupLine(report) +
                   "\n\nMann-Whitney U / (n m) per env, averaged "
                   "over envs; 95% stratified independent bootstrap CIs.\n";
  for (results::ContextSet set : PaperContextSets()) {
    const std::string name = ContextSetName(set);
    absl::StrAppend(&md, "\n## ", name, "\n\n");
    std::vector<std::string> header = {"X \\ Y"};
    header.insert(header.end(), report.methods.begin(), report.methods.end());
    ReportTable table(header);
    for (const std::string& x : report.methods) {
      std::vector<std::string> row = {x};
      for (const std::string& y : report.methods) {
        auto it = cells.find({name, x, y});
        row.push_back(it == cells.end()
                          ? "–"
                          : absl::StrFormat("%.2f [%.2f, %.2f]", it->second->poi.point,
                                            it->second->poi.lower, it->second->poi.upper));
      }
      table.AddRow(row);
    }
    md += table.Markdown();
  }
  return md;
}

std::string LearningCurvesCsv(const std::vector<CurveRow>& rows) {
  ReportTable table({"env", "method", "set", "step", "mean", "std", "num_seeds"});
  for (const CurveRow& r : rows) {
    table.AddRow({r.env, r.method, r.set, absl::StrCat(r.step), CsvNumber(r.mean), CsvNumber(r.std),
                  absl::StrCat(r.num_seeds)});
  }
  return table.Csv();
}

std::string RepresentationCsv(const std::vector<ProbeRow>& rows) {
  ReportTable table({"env", "method", "r2_mean", "r2_std", "num_runs", "r2_per_context"});
  for (const ProbeRow& r : rows) {
    std::vector<std::string> per_context;
    for (size_t d = 0; d < r.context_names.size(); ++d) {
      per_context.push_back(absl::StrCat(r.context_names[d], "=", CsvNumber(r.r2_per_context[d])));
    }
    table.AddRow({r.env, r.method, CsvNumber(r.r2_mean), CsvNumber(r.r2_std),
                  absl::StrCat(r.num_runs), absl::StrJoin(per_context, ";")});
  }
  return table.Csv();
}

std::string RepresentationMarkdown(const Report& report) {
  RunKeys keys;
  for (const UsedRun& run : report.runs) {
    if (run.in_representation) keys.insert({run.env, run.method, run.seed});
  }
  ReportTable table({"Env", "Method", "R² (mean ± std)", "Runs", "R² per context dimension"});
  for (const ProbeRow& r : report.probes) {
    std::vector<std::string> per_context;
    for (size_t d = 0; d < r.context_names.size(); ++d) {
      per_context.push_back(absl::StrFormat("%s %.3f", r.context_names[d], r.r2_per_context[d]));
    }
    table.AddRow({r.env, r.method, absl::StrFormat("%.3f ± %.3f", r.r2_mean, r.r2_std),
                  absl::StrCat(r.num_runs), absl::StrJoin(per_context, ", ")});
  }
  return "# Linear-probe R² from z to the true context (paper §5.5)\n\n" +
         (keys.empty() ? std::string("No run carries z samples.")
                       : SetupLine(report.setup, In(keys))) +
         "\n\n" + table.Markdown();
}

std::string TsneCsv(const std::vector<TsnePoint>& points) {
  ReportTable table({"env", "method", "seed", "x", "y", "context_index"});
  for (const TsnePoint& p : points) {
    table.AddRow({p.env, p.method, absl::StrCat(p.seed), CsvNumber(p.x), CsvNumber(p.y),
                  absl::StrCat(p.context_index)});
  }
  return table.Csv();
}

// warnings, then evidence_warnings
std::vector<std::string> AllWarnings(const Report& report) {
  std::vector<std::string> all = report.warnings;
  all.insert(all.end(), report.evidence_warnings.begin(), report.evidence_warnings.end());
  return all;
}

std::string WarningsText(const std::vector<std::string>& warnings) {
  std::string text;
  for (const std::string& w : warnings) absl::StrAppend(&text, w, "\n");
  return text;
}

// What index.md states and links: the tables written, skipped.txt if the runs came from
// results directories, and the caller's extra files.
IndexContents IndexFor(const Report& report, const ReportSources& sources,
                       const std::vector<std::string>& warnings) {
  IndexContents index;
  index.title =
      absl::StrCat("Report on ", report.runs.size(), report.runs.size() == 1 ? " run" : " runs",
                   ": ", report.envs.size(), report.envs.size() == 1 ? " env" : " envs", " × ",
                   report.methods.size(), report.methods.size() == 1 ? " method" : " methods");
  index.results_dirs = sources.results_dirs;
  index.num_skipped = sources.num_skipped;
  index.setup = &report.setup;
  index.warnings = warnings;
  index.runs_with_diagnostics = static_cast<int>(report.diagnostics.size());
  index.runs_without_diagnostics = report.runs_without_diagnostics;
  TablesFilled filled;
  filled.iqm = !report.iqm.empty();
  filled.representation = !report.probes.empty();
  filled.tsne = !report.tsne.empty();
  filled.profiles = !report.profiles.empty();
  filled.diagnostics = !report.diagnostics.empty();
  index.tables = ReportTables(filled);
  if (!sources.results_dirs.empty()) {
    index.tables.push_back(
        {"skipped.txt", "", "the files of the results directories not taken as runs, and why"});
  }
  for (const auto& [file, description] : sources.extra_files) {
    index.tables.push_back({file, "", description});
  }
  return index;
}

}  // namespace

absl::Status WriteReport(const Report& report, const std::string& out_dir) {
  return WriteReport(report, out_dir, ReportSources{});
}

absl::Status WriteReport(const Report& report, const std::string& out_dir,
                         const ReportSources& sources) {
  auto write = [&](absl::string_view name, const std::string& contents) {
    return WriteFileAtomically(absl::StrCat(out_dir, "/", name), contents);
  };
  CTXRL_RETURN_IF_ERROR(write("aer.csv", AerCsv(report.aer)));
  CTXRL_RETURN_IF_ERROR(write("aer.md", AerMarkdown(report)));
  CTXRL_RETURN_IF_ERROR(write("iqm.csv", IqmCsv(report.iqm)));
  CTXRL_RETURN_IF_ERROR(write("iqm.md", IqmMarkdown(report)));
  CTXRL_RETURN_IF_ERROR(write("runs.csv", RunsCsv(report.runs)));
  CTXRL_RETURN_IF_ERROR(write("poi.csv", PoiCsv(report.poi)));
  CTXRL_RETURN_IF_ERROR(write("poi.md", PoiMarkdown(report)));
  CTXRL_RETURN_IF_ERROR(write("learning_curves.csv", LearningCurvesCsv(report.curves)));
  CTXRL_RETURN_IF_ERROR(write("representation.csv", RepresentationCsv(report.probes)));
  CTXRL_RETURN_IF_ERROR(write("representation.md", RepresentationMarkdown(report)));
  CTXRL_RETURN_IF_ERROR(write("tsne.csv", TsneCsv(report.tsne)));
  CTXRL_RETURN_IF_ERROR(write("heatmap.csv", HeatmapCsv(report.heatmap)));
  CTXRL_RETURN_IF_ERROR(write("profiles.csv", ProfilesCsv(report.profiles)));
  CTXRL_RETURN_IF_ERROR(write("diagnostics.csv", DiagnosticsCsv(report.diagnostics)));
  const std::vector<std::string> warnings = AllWarnings(report);
  CTXRL_RETURN_IF_ERROR(write("warnings.txt", WarningsText(warnings)));
  return write("index.md", IndexMarkdown(IndexFor(report, sources, warnings)));
}

}  // namespace ctxrl::eval
