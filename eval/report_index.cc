#include "eval/report_index.h"

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/check.h"
#include "eval/report_config.h"

namespace ctxrl::eval {

std::vector<IndexEntry> ReportTables(const TablesFilled& filled) {
  auto empty_if = [](bool empty, const char* why) {
    return empty ? absl::StrCat(" (empty: ", why, ")") : std::string();
  };
  return {
      {"aer.md", "aer.csv",
       "Table 2: AER per env × method × context set, mean ± std over seeds of each run's score "
       "(the better of its last two evaluations), and the normalised mean over envs"},
      {"iqm.md", "iqm.csv",
       "Figure 2's numbers: IQM, median, mean and optimality gap of the normalised scores per "
       "set and method, with 95% stratified-bootstrap CIs" +
           empty_if(!filled.iqm, "no env has runs of every method")},
      {"poi.md", "poi.csv",
       "probability of improvement P(X > Y) of every method over every other, per set, with "
       "95% CIs" +
           empty_if(!filled.iqm, "no env has runs of every method")},
      {"learning_curves.csv", "",
       "AER mean and std over seeds at every evaluation step, per env × method × set"},
      {"representation.md", "representation.csv",
       "linear-probe R² from the inferred context z to the true context, per env × method and "
       "per context parameter (paper §5.5)" +
           empty_if(!filled.representation, "no run carries z samples")},
      {"tsne.csv", "",
       "a t-SNE embedding of one run's z per env × method, each point with its context (Fig. 3)" +
           empty_if(!filled.tsne, "no z samples, or t-SNE turned off")},
      {"heatmap.csv", "",
       "each context's mean episode return at the last evaluation, mean and std over seeds, "
       "with the context's parameters, per env × method × set"},
      {"profiles.csv", "",
       "performance profiles: the fraction of runs whose normalised score exceeds τ, for τ in "
       "[0, 1], per set and method, with 95% bootstrap bands (over the IQM's runs)" +
           empty_if(!filled.profiles, "no IQM, or profiles turned off")},
      {"diagnostics.csv", "",
       "the training diagnostics (losses, alpha, ...) of every run that has them: env, method, "
       "seed, update, name, value" +
           empty_if(!filled.diagnostics, "no run carries diagnostics")},
      {"runs.csv", "", "every run, its scores on the three sets and the tables it entered"},
      {"warnings.txt", "", "the warnings above, one a line"},
  };
}

std::string IndexMarkdown(const IndexContents& contents) {
  CTXRL_CHECK(contents.setup != nullptr) << "an index without the runs' setup";
  std::string md = absl::StrCat("# ", contents.title, "\n\n");
  if (!contents.results_dirs.empty()) {
    absl::StrAppend(&md, "Read from ", absl::StrJoin(contents.results_dirs, ", "), " (",
                    contents.num_skipped, contents.num_skipped == 1 ? " file" : " files",
                    " skipped, listed in [skipped.txt](skipped.txt)). ");
  }
  absl::StrAppend(&md,
                  contents.warnings.empty()
                      ? "No warnings."
                      : absl::StrCat("**", contents.warnings.size(),
                                     contents.warnings.size() == 1 ? " warning" : " warnings",
                                     "** (below, and in [warnings.txt](warnings.txt))."),
                  "\n\n");
  md += SetupMarkdown(*contents.setup);

  md += "\n## Warnings\n\n";
  if (contents.warnings.empty()) md += "None.\n";
  for (const std::string& warning : contents.warnings) absl::StrAppend(&md, "- ", warning, "\n");

  md += "\n## Tables\n\n";
  for (const IndexEntry& entry : contents.tables) {
    absl::StrAppend(&md, "- [", entry.file, "](", entry.file, ")");
    if (!entry.csv.empty()) absl::StrAppend(&md, " ([csv](", entry.csv, "))");
    absl::StrAppend(&md, ": ", entry.description, "\n");
  }

  absl::StrAppend(&md, "\n## Figures\n\n", kFiguresBegin, "\n",
                  "Not drawn: `python3 eval/plot_results.py --tables=DIR --out=DIR` draws them "
                  "from this directory's CSV files (//eval:aggregate does unless --plots=false).\n",
                  kFiguresEnd, "\n");

  absl::StrAppend(
      &md, "\n## Training diagnostics\n\n", contents.runs_with_diagnostics,
      contents.runs_with_diagnostics == 1 ? " run carries" : " runs carry",
      " training diagnostics (in diagnostics.csv); ", contents.runs_without_diagnostics,
      contents.runs_without_diagnostics == 1 ? " run has" : " runs have",
      " none (written before diagnostics existed, with diagnostics_every 0, or shorter than "
      "diagnostics_every updates).\n");
  return md;
}

}  // namespace ctxrl::eval
