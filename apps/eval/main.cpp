// odamot-eval (./odamot eval): scores tracker output against ground truth
// with the KITTI devkit's CLEAR MOT or the MOTChallenge convention, plus HOTA
// and IDF1, and prints the paper-style table. See --help.

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "logged_boxes.hpp"
#include "odamot/common/command_line.hpp"
#include "odamot/common/error.hpp"
#include "odamot/eval.hpp"
#include "odamot/tools/plot_script.hpp"

namespace {

namespace fs = std::filesystem;
using namespace odamot::eval;

struct Options {
  std::string gt, results, log, channel = "TRACKS", format = "auto", convention = "auto", cls = "car", seqmap, name,
                                json, plot;
  std::vector<std::string> sequences, compare;
  int max_frames = -1;
  bool markdown = false, per_sequence = false;
};

const odamot::CommandLineSpec& commandLineSpec() {
  static const odamot::CommandLineSpec spec = [] {
    const Options defaults;
    odamot::CommandLineSpec s(
        "odamot-eval",
        "odamot-eval --gt PATH (--results PATH | --log FILE) [options]\n"
        "       odamot-eval --compare A.json B.json ... [--markdown] [--plot DIR]",
        "Scores one tracker's output. KITTI ground truth is scored with the KITTI devkit's CLEAR MOT rules, "
        "MOTChallenge ground truth with TrackEval's rules of its benchmark (MOT15, MOT16/17, MOT20); HOTA and IDF1 "
        "are computed as TrackEval computes them. Combined figures come from counts summed over the sequences.");
    s.positionals("JSON...", "with --compare: the JSON files written by --json")
        .option("gt", "PATH",
                "KITTI label folder (label_02, <seq>.txt) or one label file; MOTChallenge folder of <seq>/gt/gt.txt "
                "or one gt.txt (needed unless --compare)")
        .option("results", "PATH", "folder of <seq>.txt result files, or one file for one sequence")
        .option("log", "FILE", "an lcm-logger log of odamot::track_list_t messages instead of files")
        .option("channel", "NAME", "the log's track channel", defaults.channel)
        .option("format", "F", "kitti, mot or auto (from the ground truth)", defaults.format)
        .option("convention", "C",
                "MOTChallenge rules: mot15, mot16 (= mot17) or mot20, or auto: 9-column ground truth (class, "
                "visibility) is mot16, and mot20 when the sequence's seqinfo.ini name or folder starts with MOT20; 10 "
                "columns (world coordinates) is mot15",
                defaults.convention)
        .option("class", "C", "car or pedestrian (KITTI)", defaults.cls)
        .option("seqmap", "FILE",
                "KITTI devkit seqmap (\"0000 empty 000000 000154\"): the sequences and their frame counts", "",
                "every label file, counted to its last labelled frame")
        .option("sequences", "L", "comma-separated sequences to score", "", "all")
        .option("max-frames", "N",
                "score only the first N frames of each sequence (a run stopped early, as odamot-run --max-frames N "
                "scores itself)",
                "", "all frames")
        .option("name", "NAME", "the method's row label", "", "the results folder or log name")
        .option("json", "FILE", "write every count and figure, per sequence and combined")
        .flag("markdown", "print the table as Markdown")
        .flag("per-sequence", "add a row per sequence")
        .flag("compare", "print the combined rows of the JSON files given as arguments side by side")
        .option("plot", "DIR",
                "also draw the figures (scripts/plot_results.py, matplotlib): MOTA, HOTA and IDF1 per sequence, HOTA "
                "against alpha, TP/FP/FN/IDS per frame; of the --compare files, or of this run (its JSON written to "
                "--json, else to DIR/<name>.json)");
    return s;
  }();
  return spec;
}

std::vector<std::string> splitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

Options parseArgs(int argc, char** argv) {
  const odamot::CommandLine cl(commandLineSpec(), argc, argv);
  if (cl.help()) {
    std::cout << commandLineSpec().usage();
    std::exit(0);
  }
  Options o;
  o.gt = cl.get("gt");
  o.results = cl.get("results");
  o.log = cl.get("log");
  o.channel = cl.get("channel");
  o.format = cl.choice("format", {"kitti", "mot", "auto"});
  o.convention = cl.get("convention");
  o.cls = cl.get("class");
  o.seqmap = cl.get("seqmap");
  o.sequences = splitCommas(cl.get("sequences"));
  if (cl.has("max-frames")) o.max_frames = cl.integerAtLeast("max-frames", 1);
  o.name = cl.get("name");
  o.json = cl.get("json");
  o.plot = cl.get("plot");
  o.markdown = cl.flag("markdown");
  o.per_sequence = cl.flag("per-sequence");
  o.compare = cl.positional();
  if (cl.flag("compare") != !o.compare.empty()) {
    throw odamot::UsageError(o.compare.empty() ? "--compare needs JSON files"
                                               : "unexpected argument '" + o.compare.front() + "' (without --compare)");
  }
  if (!o.compare.empty()) return o;
  if (o.gt.empty()) throw odamot::UsageError("--gt is required");
  if (o.results.empty() == o.log.empty()) throw odamot::UsageError("give exactly one of --results and --log");
  if (o.convention != "auto") {
    try {
      conventionFromName(o.convention);
    } catch (const std::invalid_argument& e) {
      throw odamot::UsageError(std::string("--convention: ") + e.what());
    }
  }
  return o;
}

std::string defaultName(const Options& o) {
  if (!o.name.empty()) return o.name;
  const fs::path p = fs::absolute(o.log.empty() ? o.results : o.log).lexically_normal();
  const fs::path named = p.filename().empty() ? p.parent_path() : p;
  return fs::is_directory(named) || !o.log.empty() ? named.filename().string() : named.stem().string();
}

MethodScores evaluate(const Options& o) {
  const FileFormat format = o.format == "auto"    ? detectFormat(o.gt)
                            : o.format == "kitti" ? FileFormat::Kitti
                                                  : FileFormat::Mot;
  if (!o.seqmap.empty() && format != FileFormat::Kitti)
    throw std::invalid_argument("--seqmap is for KITTI ground truth");
  std::optional<Convention> forced;
  if (o.convention != "auto") forced = conventionFromName(o.convention);
  GroundTruthSet set = findGroundTruth(o.gt, format, o.seqmap, o.sequences, forced);
  MethodScores scores;
  scores.method = defaultName(o);
  scores.options.convention = set.convention;
  scores.options.kitti_class = kittiClassFromName(o.cls);
  const KittiClass cls = scores.options.kitti_class;

  odamot::eval_app::LoggedBoxes log;
  if (!o.log.empty()) {
    std::vector<SequenceRange> ranges;
    for (const auto& s : set.sequences) ranges.push_back(s.range);
    log = odamot::eval_app::readLoggedBoxes(o.log, o.channel, ranges,
                                            format == FileFormat::Kitti ? kittiClassName(cls) : "");
    for (const auto& other : log.other_sequences) {
      std::cerr << "odamot-eval: " << o.log << ": sequence " << other << " has no ground truth; not scored\n";
    }
    if (o.sequences.empty()) {  // without a selection, score the sequences the log has
      std::vector<GroundTruthSequence> present;
      for (const auto& s : set.sequences) {
        if (log.sequences.count(s.range.name)) present.push_back(s);
      }
      if (present.empty()) throw odamot::InputError(o.log, 0, "no track list for any ground truth sequence");
      set.sequences = present;
    }
  }
  std::cerr << "odamot-eval: "
            << (format == FileFormat::Kitti
                    ? "KITTI devkit rules, class " + kittiClassName(cls)
                    : "MOTChallenge " + conventionName(set.convention) + " rules (from " + set.convention_from + ")")
            << ", " << set.sequences.size() << " sequence(s), frame counts from " << set.frame_counts_from
            << (o.max_frames > 0 ? ", at most " + std::to_string(o.max_frames) + " frames each" : std::string())
            << "\n";

  if (o.log.empty()) {
    std::vector<std::string> warnings;
    scores = scoreResultFiles(set, o.results, {scores.method, cls, o.max_frames}, warnings);
    for (const auto& w : warnings) std::cerr << "odamot-eval: warning: " << w << "\n";
    return scores;
  }
  for (const auto& seq : set.sequences) {
    const SequenceBoxes gt = firstFrames(loadGroundTruth(set, seq, cls), o.max_frames);
    const auto it = log.sequences.find(seq.range.name);
    const SequenceBoxes empty(seq.range, o.log);
    scores.sequences.push_back(evaluateSequence(
        gt, firstFrames(it == log.sequences.end() ? empty : it->second, o.max_frames), scores.options));
  }
  scores.combined = combineScores(scores.sequences, "combined");
  return scores;
}

// A file name for a method's label: letters, digits, '.', '_' and '-' kept.
std::string fileName(const std::string& label) {
  std::string out;
  for (char c : label) out += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_';
  return out.empty() ? "run" : out;
}

void drawFigures(const std::string& dir, const std::vector<std::string>& json_files) {
  std::vector<std::string> args = {"eval", "--out", dir};
  args.insert(args.end(), json_files.begin(), json_files.end());
  odamot::tools::runPlotScript(args);
}

int run(const Options& o) {
  const TableStyle style = o.markdown ? TableStyle::Markdown : TableStyle::Terminal;
  std::vector<SummaryRow> rows;
  if (!o.compare.empty()) {
    for (const auto& file : o.compare) rows.push_back(readSummaryRow(file));
    std::cout << formatTable(rows, style);
    if (!o.plot.empty()) drawFigures(o.plot, o.compare);
    return 0;
  }
  const MethodScores scores = evaluate(o);
  if (o.per_sequence) {
    for (const auto& s : scores.sequences) rows.push_back(summaryRow(scores.method + " " + s.name, s));
  }
  rows.push_back(summaryRow(scores.method, scores.combined));
  std::cout << formatTable(rows, style);
  std::string json = o.json;
  if (json.empty() && !o.plot.empty()) {
    fs::create_directories(o.plot);
    json = (fs::path(o.plot) / (fileName(scores.method) + ".json")).string();
  }
  if (!json.empty()) writeJson(json, scores);
  if (!o.plot.empty()) drawFigures(o.plot, {json});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parseArgs(argc, argv));
  } catch (const odamot::UsageError& e) {
    return odamot::reportUsageError(commandLineSpec(), e);
  } catch (const std::invalid_argument& e) {
    std::cerr << "odamot-eval: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "odamot-eval: " << e.what() << "\n";
    return 1;
  }
}
