// slam_offline: PF-TinySLAM over recorded bags, without a ROS master. Reads
// scans and tf through the rosbag API, processes every scan as fast as it can,
// and writes the map, the trajectory and a summary.
//
//   slam_offline --bag FILE [--bag FILE ...] --out DIR [--params FILE.yaml]
//                [--scan-topic /scan] [--progress | --quiet] [_name:=value ...]
//                [--load-state FILE [--initial-pose X,Y,YAW]] [--save-state FILE]
//   slam_offline --bag FILE --out DIR --localize MAP.yaml [--initial-pose X,Y,YAW] ...
//   slam_offline --print-params | --print-params-markdown | --print-gmapping-markdown
//   slam_offline --print-localization-markdown | --print-amcl-markdown
#include <iostream>
#include <string>
#include <vector>

#include "amcl_names.h"
#include "gmapping_names.h"
#include "localization_params.h"
#include "localization_runner.h"
#include "minor/atomic_file.h"
#include "offline_runner.h"
#include "param_source.h"
#include "slam_params.h"
#include "slam_state_io.h"

namespace {

void usage() {
  std::cerr
      << "usage: slam_offline --bag FILE [--bag FILE ...] --out DIR [--params FILE.yaml]\n"
         "                    [--scan-topic /scan] [--progress | --quiet] [_name:=value ...]\n"
         "                    [--load-state FILE [--initial-pose X,Y,YAW]] [--save-state FILE]\n"
         "       slam_offline --bag FILE --out DIR [--params FILE.yaml] --localize MAP.yaml\n"
         "                    [--initial-pose X,Y,YAW]\n"
         "  --progress  a new progress line every 10 s\n"
         "  --quiet     no progress line\n"
         "  (default: on a terminal one line rewritten every 2 s, else a line every 10 % of\n"
         "   the scans; all on stderr)\n"
         "  --save-state FILE    write the state to go on from (pose graph, scans, grid,\n"
         "                       parameters) at the end of the run\n"
         "  --load-state FILE    resume a saved state before the first scan\n"
         "  --localize MAP.yaml  localize in a saved map instead of mapping (writes\n"
         "                       trajectory.csv and summary.yaml)\n"
         "  --initial-pose X,Y,YAW  where the robot stands at the first scan (m, m, rad, map\n"
         "                       frame); with --load-state, default: the resume_pose\n"
         "                       parameter, else where the saved run stopped if the first\n"
         "                       scan fits there, else found by a global search of the\n"
         "                       loaded map (resume_check_pose); with --localize, default:\n"
         "                       found by a global search\n"
         "       slam_offline --print-params | --print-params-markdown | "
         "--print-gmapping-markdown\n"
         "       slam_offline --print-localization-markdown | --print-amcl-markdown\n";
}

struct Arguments {
  std::vector<std::string> bags;
  std::string out_dir, params_file, scan_topic = "/scan", localize_map;
  std::string save_state, load_state, initial_pose;
  std::vector<std::pair<std::string, std::string>> overrides;
  bool print_params = false, print_markdown = false, print_gmapping = false, help = false;
  bool print_localization = false, print_amcl = false;
  minor::OfflineRunner::Progress progress = minor::OfflineRunner::Progress::kAuto;
};

// Returns false (after saying why) on an argument it does not know.
bool parseArguments(int argc, char** argv, Arguments* args) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&](const char* what, std::string* value) {
      if (i + 1 >= argc) {
        std::cerr << "slam_offline: " << a << " needs " << what << "\n";
        return false;
      }
      *value = argv[++i];
      return true;
    };
    std::string value;
    if (a == "--bag") {
      if (!next("a file", &value))
        return false;
      args->bags.push_back(value);
    } else if (a == "--out") {
      if (!next("a folder", &args->out_dir))
        return false;
    } else if (a == "--params") {
      if (!next("a YAML file", &args->params_file))
        return false;
    } else if (a == "--scan-topic") {
      if (!next("a topic", &args->scan_topic))
        return false;
    } else if (a == "--save-state") {
      if (!next("a file", &args->save_state))
        return false;
    } else if (a == "--load-state") {
      if (!next("a file", &args->load_state))
        return false;
    } else if (a == "--localize") {
      if (!next("a map YAML file", &args->localize_map))
        return false;
    } else if (a == "--initial-pose") {
      if (!next("X,Y,YAW", &args->initial_pose))
        return false;
    } else if (a == "--progress") {
      args->progress = minor::OfflineRunner::Progress::kLines;
    } else if (a == "--quiet") {
      args->progress = minor::OfflineRunner::Progress::kQuiet;
    } else if (a == "--print-params") {
      args->print_params = true;
    } else if (a == "--print-params-markdown") {
      args->print_markdown = true;
    } else if (a == "--print-gmapping-markdown") {
      args->print_gmapping = true;
    } else if (a == "--print-localization-markdown") {
      args->print_localization = true;
    } else if (a == "--print-amcl-markdown") {
      args->print_amcl = true;
    } else if (a == "-h" || a == "--help") {
      args->help = true;
    } else if (a.size() > 3 && a[0] == '_' && a.find(":=") != std::string::npos) {
      const size_t eq = a.find(":=");
      args->overrides.emplace_back(a.substr(1, eq - 1), a.substr(eq + 2));
    } else {
      std::cerr << "slam_offline: unknown argument '" << a << "'\n";
      return false;
    }
  }
  return true;
}

}  // namespace

// The run's parameters: defaults, --params, then _name:=value. False (after
// saying why) on a name we do not know or a value out of range.
bool readParams(const Arguments& args, minor::NodeParams* params) {
  minor::MapParamSource source;
  if (!args.params_file.empty()) {
    std::string err;
    if (!source.loadYaml(args.params_file, &err)) {
      std::cerr << "slam_offline: " << err << "\n";
      return false;
    }
  }
  for (const auto& kv : args.overrides)
    source.set(kv.first, kv.second);
  const std::vector<std::string> errors = minor::loadParams(source, params);
  // Every name given must be a parameter we know: typos should not pass silently.
  const std::vector<std::string> unknown = minor::unknownParams(source);
  for (const std::string& name : unknown) {
    const std::string hint = minor::gmappingHint(name);
    std::cerr << "slam_offline: unknown parameter '" << name << "'" << (hint.empty() ? "" : ": ")
              << hint << "\n";
  }
  for (const std::string& e : errors)
    std::cerr << "slam_offline: bad parameter " << e << "\n";
  if (!unknown.empty() || !errors.empty())
    return false;
  return true;
}

// Maps the bags (resuming a saved state first when asked) and writes what
// mapping gives; the process's exit code.
// After the bags: the outputs, the state to go on from, and what the user should
// know about the run; the process's exit code.
int finishMapping(const Arguments& args, minor::OfflineRunner& runner,
                  const minor::ResumeSource& resume, minor::Mapper* mapper) {
  std::string error;
  const minor::ScanProcessor* processor = runner.processor();
  if (processor && processor->localizing()) {
    // Nothing of the bag is mapped onto a map the robot was never found in.
    std::cerr << "slam_offline: the robot was not found in the loaded map by the end of the "
                 "bags: "
              << processor->resumePlacement() << "; nothing mapped, no output written\n";
    return 3;
  }
  if (!processor || processor->filter().scanCount() == 0) {
    const minor::ScanCounts c = processor ? processor->counts() : minor::ScanCounts();
    std::cerr << "slam_offline: no scan could be processed (" << runner.counts().scans << " read, "
              << c.no_tf << " without tf, " << c.rejected << " rejected)\n";
    return 3;
  }
  std::string summary;
  if (!runner.writeOutputs(args.out_dir, &summary, &error)) {
    std::cerr << "slam_offline: " << error << "\n";
    return 4;
  }
  std::cout << summary;
  if (!args.load_state.empty()) {
    const std::string placement = processor->resumePlacement();
    std::cerr << "slam_offline: "
              << minor::describeResume(minor::describeSource(resume),
                                       processor->mapper().resumeReport())
              << (placement.empty() ? "" : "; " + placement) << "\n";
  }
  if (!args.save_state.empty()) {
    std::string message;
    const bool saved =
        mapper && minor::writeState(mapper->captureState(), args.save_state, &message);
    std::cerr << "slam_offline: " << message << "\n";
    if (!saved)
      return 4;
  }
  // Say when the map may be wrong: closures that the optimised graph could not
  // agree with were disabled (two places taken for one, or odometry that failed).
  const minor::LoopStats loop = processor->mapper().loopStats();
  if (loop.disagree)
    std::cerr << "slam_offline: warning: " << loop.rejected_residual
              << " loop closure(s) disagreed with the rest of the graph and were dropped "
                 "(largest residual after optimisation "
              << loop.max_residual << " sigma): check the map before trusting it\n";
  return 0;
}

int runMapping(const Arguments& args, const minor::NodeParams& params) {
  // Before the first scan: a long bag must not be lost to a folder we cannot write.
  std::string error;
  if (!minor::prepareOutputFolder(args.out_dir, &error)) {
    std::cerr << "slam_offline: " << error << "\n";
    return 2;
  }
  if (!args.save_state.empty()) {
    const minor::AtomicFile probe(args.save_state);
    if (!probe.ok()) {
      std::cerr << "slam_offline: " << probe.error() << "\n";
      return 2;
    }
  }
  // A state to resume is read and checked before the bag, and restored before
  // its first scan. Where the robot stands: --initial-pose, else resume_pose,
  // else found in the loaded map (resume_check_pose).
  minor::ResumeSource resume;
  std::optional<minor::Pose2D> initial_pose;
  const std::string pose_text = !args.initial_pose.empty() ? args.initial_pose : params.resume_pose;
  if (!pose_text.empty() && !args.load_state.empty()) {
    minor::Pose2D pose;
    if (!minor::parsePose(pose_text, &pose, &error)) {
      std::cerr << "slam_offline: " << error << "\n";
      return 2;
    }
    initial_pose = pose;
  } else if (!args.initial_pose.empty()) {
    std::cerr << "slam_offline: --initial-pose needs --load-state or --localize\n";
    return 2;
  }
  if (!args.load_state.empty()) {
    if (!minor::loadResumeSource(args.load_state, params.slam, &resume, &error)) {
      std::cerr << "slam_offline: " << error << "\n";
      return 2;
    }
    for (const std::string& note : resume.notes)
      std::cerr << "slam_offline: warning: " << note << "\n";
  }
  minor::OfflineRunner runner(params);
  runner.setProgress(args.progress);
  minor::Mapper* mapper = nullptr;
  runner.setBeforeFirstScan([&](minor::ScanProcessor* processor) {
    mapper = &processor->mapper();
    std::string why;
    if (!args.load_state.empty() && !processor->resume(resume, initial_pose, &why))
      std::cerr << "slam_offline: " << why << "\n";
  });
  if (!runner.play(args.bags, args.scan_topic, &error)) {
    std::cerr << "slam_offline: " << error << "\n";
    return 2;
  }
  return finishMapping(args, runner, resume, mapper);
}

int main(int argc, char** argv) {
  Arguments args;
  if (!parseArguments(argc, argv, &args)) {
    usage();
    return 2;
  }
  if (args.help) {
    usage();
    return 0;
  }
  if (args.print_gmapping) {
    std::cout << minor::formatGmappingMarkdown();
    return 0;
  }
  // localization_node's tables (docs/localization.md), its defaults as it loads them.
  if (args.print_localization) {
    std::cout << minor::formatLocalizationParamsMarkdown();
    return 0;
  }
  if (args.print_amcl) {
    std::cout << minor::formatAmclMarkdown();
    return 0;
  }
  minor::NodeParams params;
  if (!readParams(args, &params))
    return 2;
  if (args.print_params) {
    std::cout << minor::formatParams(params);
    return 0;
  }
  if (args.print_markdown) {
    std::cout << minor::formatParamsMarkdown(params);
    return 0;
  }
  if (args.bags.empty() || args.out_dir.empty()) {
    usage();
    return 2;
  }

  if (!args.localize_map.empty()) {
    if (!args.load_state.empty() || !args.save_state.empty()) {
      std::cerr << "slam_offline: --localize maps nothing: it takes no --load-state or "
                   "--save-state\n";
      return 2;
    }
    return minor::runOfflineLocalization(params, args.localize_map, args.initial_pose, args.bags,
                                         args.scan_topic, args.out_dir);
  }

  return runMapping(args, params);
}
