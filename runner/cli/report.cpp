// stancesweep report STORE.h5... -o report.html [--task CONFIG@D|ID] [--x AXIS] [--group AXIS] [--heatmap X,Y]
//                    [--format html|svg] [--model FILE]
#include "results/report/report.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>

#include "core/common/input_error.h"
#include "core/model/osim_reader.h"
#include "core/rig/posture.h"
#include "core/study/muscle_groups.h"
#include "runner/cli/commands.h"
#include "runner/cli/exit_codes.h"
#include "runner/cli/task_selector.h"
#include "runner/cli/version.h"
#include "runner/spec/sha256.h"
#include "runner/spec/spec_reader.h"

namespace stancesweep::cli {

namespace {

namespace report = results::report;

struct ReportCommandOptions {
  std::vector<std::string> stores;
  std::string output;
  std::string x_axis, group_axis, heatmap_axes;
  std::string format = "html";
  TaskSelector task;
  std::string model_file;  // empty: the model the store names
};

std::string posture_description(const spec::ModelSection& m) {
  std::string text = m.posture == "stance" ? "stance (method.md 2.2: knee flexed 16 deg)" : m.posture;
  for (const auto& [coordinate, value] : m.posture_overrides) text += fmt::format(", {} = {}", coordinate, value);
  return text;
}

// For a store written before it kept the muscle groups: the groups at the
// study's initial posture, posing the model the store names (or --model) at the
// posture of the store's effective specification (docs/report.md).
report::MuscleGroupsInfo groups_from_model(const results::Provenance& p, const std::string& store_path, const std::string& model_path) {
  model::Model model = model::read_osim_file(model_path);
  std::string absolute_model = std::filesystem::absolute(model_path).string();
  // The stored specification names the model as it was found when the sweep
  // ran; pointing it at the file found now lets it be read wherever that is.
  spec::SweepSpec spec = spec::read_spec_text(p.effective_toml, store_path + ": study/effective_toml", {"model.file=" + absolute_model});
  report::MuscleGroupsInfo info;
  for (const study::MuscleGroup& g : study::muscle_groups(model, rig::initial_posture(model, spec.model.posture, spec.model.posture_overrides)))
    info.groups.push_back({g.joint, g.action, g.muscles});
  info.source = "model";
  info.model_file = model_path;
  info.posture = posture_description(spec.model);
  if (spec::sha256_hex_of_file(model_path) != p.model_sha256)
    info.warning =
        fmt::format("the SHA-256 of {} differs from the store's model ({}): the groups may not be those of the model the study ran",
                    model_path, p.model_sha256);
  return info;
}

report::MuscleGroupsInfo muscle_groups_for(const results::Store& store, const std::string& requested_model) {
  results::StudyDefinition definition = store.definition();
  const results::Provenance& p = definition.provenance;
  if (!requested_model.empty() && !std::filesystem::is_regular_file(requested_model))
    throw InputError({requested_model, 0, "--model"}, "model file not found");
  if (!definition.muscle_groups.empty()) {
    // build_report reads the store's own: the model is not opened.
    if (!requested_model.empty())
      spdlog::warn("--model {} is not used: {} holds the muscle groups the sweep found", requested_model, store.path());
    return {};
  }
  if (!requested_model.empty()) return groups_from_model(p, store.path(), requested_model);
  report::MuscleGroupsInfo info;
  if (!std::filesystem::is_regular_file(p.model_file)) {
    info.unavailable = fmt::format("the study's model file {} is not there now; pass --model FILE to name it", p.model_file);
    return info;
  }
  try {
    return groups_from_model(p, store.path(), p.model_file);
  } catch (const InputError& e) {
    // The report still shows everything else; the page says why the groups are missing.
    info.unavailable = e.what();
    return info;
  }
}

int run_report(const ReportCommandOptions& o) {
  std::vector<results::Store> stores;
  for (const std::string& path : o.stores) stores.push_back(results::Store::open(path, results::Store::Access::ReadOnly));
  const results::Store& first = stores.front();
  std::optional<std::int64_t> task_id;
  if (o.task.given()) task_id = resolve_task(o.task, first.definition(), first.path());
  report::ReportOptions options{task_id, muscle_groups_for(first, o.model_file), stancesweep_version(), o.x_axis, o.group_axis,
                                o.heatmap_axes};
  std::vector<const results::Store*> read;
  for (const results::Store& s : stores) read.push_back(&s);
  report::Report r = report::build_report(read, std::move(options));
  if (o.format == "svg") {
    std::vector<std::string> files = report::write_report_svgs(r, o.output);
    spdlog::info("wrote {} SVG files into {}", files.size(), o.output);
  } else {
    report::write_report_html(r, o.output);
    spdlog::info("wrote {}", o.output);
  }
  return kExitSuccess;
}

}  // namespace

void add_report_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("report", "One self-contained HTML page with the study's plots (or one SVG per plot)");
  auto o = std::make_shared<ReportCommandOptions>();
  cmd->add_option("STORE", o->stores,
                  "Results stores (.h5): one, the parts of one study (combined), or several studies (side by side in the axis figures)")
      ->required();
  cmd->add_option("-o,--output", o->output, "The HTML file to write; with --format svg, the folder for the SVG files")->required();
  add_task_options(cmd, o->task, "Task whose COM and base of support are plotted over time (default: the largest |D| that falls after the platform stopped, of the first muscle model; the page offers each configuration's as well)");
  cmd->add_option("--format", o->format, "html: one page; svg: one <plot-id>.svg per plot, for papers")
      ->check(CLI::IsMember({"html", "svg"}))
      ->capture_default_str();
  cmd->add_option("--x", o->x_axis,
                  "Axis along x of the overall-stability figure: target_stiffness (default), muscle_model, store or a swept key "
                  "(rig.contact.stiffness)");
  cmd->add_option("--group", o->group_axis, "Axis with one line per value in the overall-stability figure (default: muscle_model)");
  cmd->add_option("--heatmap", o->heatmap_axes,
                  "X,Y: the two axes of the overall-stability heat map (default: --x and the first other axis with several values)");
  cmd->add_option("--model", o->model_file,
                  "Model file for the muscle groups of a store written before stores kept them, when the one the store names has moved");
  cmd->callback([&action, o] { action = [o] { return run_report(*o); }; });
}

}  // namespace stancesweep::cli
