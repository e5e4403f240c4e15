// File: eval/report_csv.h
//
// The cell formatting every report table shares: CSV fields and numbers. Tables are laid out
// by eval/report_table.h.
#ifndef CTXRL_EVAL_REPORT_CSV_H_
#define CTXRL_EVAL_REPORT_CSV_H_

#include <string>

#include "absl/strings/string_view.h"

namespace ctxrl::eval {

// `s` as one CSV field: quoted (with doubled quotes) when it holds a comma, quote or newline.
std::string CsvField(absl::string_view s);

// A number as the CSV files write it: %.10g ("0.1", "1e-05", "nan", "inf").
std::string CsvNumber(double v);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_REPORT_CSV_H_
