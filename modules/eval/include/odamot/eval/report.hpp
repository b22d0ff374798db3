#pragma once

// Output of the evaluator: the paper-style table (terminal or Markdown) and
// the JSON file with every count and figure, per sequence and combined.

#include <map>
#include <string>
#include <vector>

#include "odamot/eval/evaluation.hpp"

namespace odamot::eval {

// One method's scores.
struct MethodScores {
  std::string method;
  EvaluationOptions options;
  std::vector<SequenceScores> sequences;
  SequenceScores combined;  // combineScores(sequences)
};

// One table row: a label and the values of the table's columns by key.
struct SummaryRow {
  std::string label;
  std::map<std::string, double> values;
};

// The table's columns, in order: the paper's CLEAR MOT columns (MOTA, MOTP,
// MT, ML, Recall, Precision, FAR, IDS, FRG) then HOTA, DetA, AssA and IDF1.
std::vector<std::string> tableColumnKeys();

SummaryRow summaryRow(const std::string& label, const SequenceScores& scores);

enum class TableStyle { Terminal, Markdown };

// Ratios print as percentages with 2 decimals (FAR too, as the paper does),
// counts as integers, undefined values as "n/a".
std::string formatTable(const std::vector<SummaryRow>& rows, TableStyle style);

// Everything, deterministic: the same scores give the same bytes. Each
// sequence also carries "per_frame": {"frame": [...], "tp", "fp", "fn", "ids"}
// (FrameCounts of every frame, numbered as the evaluator numbers them: KITTI's
// own frames, MOTChallenge's minus 1), which scripts/plot_results.py plots.
std::string toJson(const MethodScores& scores);
// Writes toJson(scores), creating the file's folder; InputError when the
// folder or the file cannot be written.
void writeJson(const std::string& path, const MethodScores& scores);

// The combined row of a file written by writeJson, labelled with its method.
// Throws InputError naming the file and the missing or malformed key.
SummaryRow readSummaryRow(const std::string& json_path);

}  // namespace odamot::eval
