// `ps1x run SHADER.psh ...`: one shader on a full-screen quad, the input contract every engine
// shares (flags and defaults in run/run_options.h, README "ps1x run").
// Flow: read -> Parse -> Validate (diagnostics as `ps1x check` prints them, exit 1) -> MakePlan ->
// the engine (one dispatch table, kEngineTable) -> -o image, --dump, --trace, --json summary.
// Exit codes: 0 ran; 1 invalid shader; 2 bad flag, unreadable input, engine not in this build.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "asm/parser.h"
#include "asm/printer.h"
#include "cli/commands.h"
#include "common/atomic_file.h"
#include "engine/dump.h"
#include "engine/engine.h"
#include "engine/gl_engines.h"
#include "image/contact_sheet.h"
#include "image/image_io.h"
#include "image/register_dump.h"
#include "profile/profile.h"
#include "reference/interpreter.h"
#include "run/run_options.h"
#include "validate/plan.h"
#include "validate/validate.h"

namespace ps1x::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using run::AddRunFlags;
using run::FillPixelInputs;
using run::ParseRunFlags;
using run::RunFlags;
using run::RunOptions;

// ---------------------------------------------------------------------------------------------
// Engines: run_options.h names them; src/engine runs them (one dispatch point for run, render,
// golden and bench).

std::optional<engine::RunOutput> RunEngine(const RunOptions& o, const Program& program,
                                           const Plan& plan, const Profile& profile,
                                           std::string* reason) {
  const Engine kind = o.engine;
  engine::Session session(o.backend);
  engine::RunRequest request;
  request.program = &program;
  request.plan = &plan;
  request.profile = &profile;
  request.inputs = &o.inputs;
  request.options.trace_pixel = o.trace;
  request.options.keep_stage_images = !o.dump.empty();  // per-stage images only when dumped
  auto out = session.Run(kind, request, reason);
  // A trace is the reference interpreter's: for a GL engine, trace the same inputs on the CPU
  // (the engines are bit-identical, so the trace explains the GL pixels too).
  if (out && o.trace && !out->trace) {
    engine::RunRequest tr = request;
    tr.options.keep_stage_images = false;
    std::string ignored;
    if (auto ref = session.Run(Engine::kReference, tr, &ignored)) out->trace = ref->trace;
  }
  return out;
}

// A size whose estimated memory exceeds what the machine has is refused before anything is
// allocated (engine/gl_engines.h EstimatedRunBytes); empty when it fits.
std::string CheckMemory(const RunOptions& o, const Program& program, const Plan& plan,
                        const Profile& profile, unsigned color_mask, unsigned texcoord_mask) {
  engine::RunRequest request;
  request.program = &program;
  request.plan = &plan;
  request.profile = &profile;
  ShaderInputs size;
  size.pixels.width = o.width;
  size.pixels.height = o.height;
  request.inputs = &size;
  request.options.keep_stage_images = !o.dump.empty();
  const int planes = __builtin_popcount(color_mask) + __builtin_popcount(texcoord_mask);
  const uint64_t need = engine::EstimatedRunBytes(o.engine, request, planes);
  const uint64_t have = engine::AvailableBytes();
  if (have == 0 || need <= have) return {};
  return fmt::format(
      "--size {}x{}: the {} engine needs about {} MB here, the machine has {} MB "
      "available",
      o.width, o.height, EngineName(o.engine), need >> 20, have >> 20);
}

// ---------------------------------------------------------------------------------------------
// Values: counts -> reals -> the 8-bit render target.

// Real value of a register component: count / D on a grid, the raw float under `float` (D = 0).
double RealOf(double count, int denominator) {
  return denominator > 0 ? count / denominator : count;
}

std::string MaskLetters(uint8_t mask) {
  static constexpr char kLetters[] = "rgba";
  std::string s;
  for (int c = 0; c < 4; ++c)
    if (mask & (1u << c)) s += kLetters[c];
  return s;
}

template <typename T>
json Vec(const std::array<T, 4>& v) {
  json out = json::array();
  for (const T& x : v) out.push_back(x);
  return out;
}

// Grid counts are integers held in doubles: print them as integers (128, not 128.0); half
// counts (after modifiers) and reals stay numbers with a fraction.
json Vec(const std::array<double, 4>& v) {
  json out = json::array();
  for (double x : v) {
    if (std::isfinite(x) && std::fabs(x) < 9.0e15 && x == std::floor(x))
      out.push_back(static_cast<int64_t>(x));
    else
      out.push_back(x);
  }
  return out;
}

std::array<double, 4> Reals(const std::array<double, 4>& counts, int denominator) {
  std::array<double, 4> out{};
  for (size_t c = 0; c < 4; ++c) out[c] = RealOf(counts[c], denominator);
  return out;
}

int64_t Sum(const std::array<int64_t, 4>& v) {
  return std::accumulate(v.begin(), v.end(), int64_t{0});
}

json CountsJson(const ChannelCounts& c) {
  return json{{"clipped", Vec(c.clipped)},
              {"saturated", Vec(c.saturated)},
              {"clipped_total", Sum(c.clipped)},
              {"saturated_total", Sum(c.saturated)}};
}

std::string VersionText(const Version& v) {
  return fmt::format("ps.{}.{}", v.major, v.minor);
}

// ---------------------------------------------------------------------------------------------
// Which per-pixel planes the shader reads: every v# and t# it names (a 1.1-1.3 texture
// instruction's t# destination stands for its coordinate set TC(#)).

void PlaneMasks(const Program& p, unsigned* colors, unsigned* texcoords) {
  *colors = 0;
  *texcoords = 0;
  auto note = [&](const Register& r) {
    if (r.file == RegFile::kColor && r.index >= 0 && r.index < kMaxColors) *colors |= 1u << r.index;
    if (r.file == RegFile::kTexture && r.index >= 0 && r.index < kMaxTextureStages)
      *texcoords |= 1u << r.index;
  };
  for (const Instruction& ins : p.instructions) {
    if (ins.dst) note(ins.dst->reg);
    for (const Source& s : ins.srcs) note(s.reg);
  }
}

// ---------------------------------------------------------------------------------------------
// -o: the final r0.

std::string WriteOutput(const std::string& file, const std::string& path, const RunResult& run,
                        const Profile& profile) {
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool exr = lower.size() >= 4 && lower.compare(lower.size() - 4, 4, ".exr") == 0;
  FloatImage img;
  img.width = run.width;
  img.height = run.height;
  img.channels = 4;
  img.pixels.resize(static_cast<size_t>(run.width) * static_cast<size_t>(run.height) * 4);
  const int d = run.grid_denominator;
  for (size_t i = 0; i < run.r0.values.size() && 4 * i < img.pixels.size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      double count = run.r0.values[i][c];
      // EXR: the register's real value (count / D as one float32 division). PNG/TIFF: the byte
      // an 8-bit target holds (RegisterToUnorm8, the rule the trace's final_8bit uses), stored as
      // byte/255 so that the writer's rounding gives it back exactly.
      img.pixels[4 * i + static_cast<size_t>(c)] =
          exr ? (d > 0 ? static_cast<float>(count) / static_cast<float>(d)
                       : static_cast<float>(count))
              : static_cast<float>(RegisterToUnorm8(count, profile)) / 255.0f;
    }
  }
  return WriteImageInto(file, path, img, exr ? PixelType::kFloat : PixelType::kUint8);
}

// ---------------------------------------------------------------------------------------------
// --trace X,Y

json TraceJson(const PixelTrace& t, int d) {
  json stages = json::array();
  for (const TraceStage& s : t.stages) {
    json instructions = json::array();
    for (const TraceInstruction& ins : s.instructions) {
      json sources = json::array();
      for (const TraceSource& src : ins.sources) {
        sources.push_back(json{{"text", src.text},
                               {"counts", Vec(src.raw)},
                               {"real", Vec(Reals(src.raw, d))},
                               {"modified_counts", Vec(src.modified)},
                               {"modified_real", Vec(Reals(src.modified, d))}});
      }
      json address = json::array();
      for (const TraceValue& a : ins.address)
        address.push_back(json{{"name", a.name}, {"value", Vec(a.value)}});
      instructions.push_back(json{{"instruction", ins.instruction},
                                  {"text", ins.text},
                                  {"sources", sources},
                                  {"exact_counts", Vec(ins.exact)},
                                  {"exact_real", Vec(Reals(ins.exact, d))},
                                  {"counts", Vec(ins.result)},
                                  {"real", Vec(Reals(ins.result, d))},
                                  {"written", MaskLetters(ins.written)},
                                  {"saturated", MaskLetters(ins.saturated)},
                                  {"clipped", MaskLetters(ins.clipped)},
                                  {"address", address},
                                  {"killed", ins.killed}});
    }
    stages.push_back(json{{"stage", s.stage}, {"instructions", instructions}});
  }
  return json{{"x", t.x},
              {"y", t.y},
              {"covered", t.covered},
              {"killed", t.killed},
              {"stages", stages},
              {"final", json{{"counts", Vec(t.final_counts)},
                             {"real", Vec(t.final_real)},
                             {"8bit", Vec(t.final_8bit)}}}};
}

std::string Row(const std::string& label, const std::array<double, 4>& counts, int d,
                uint8_t mask = kMaskAll) {
  std::string out = fmt::format("    {:<22}", label);
  for (size_t c = 0; c < 4; ++c)
    out += (mask & (1u << c)) ? fmt::format(" {:>9.6g}", counts[c]) : fmt::format(" {:>9}", "-");
  if (d > 0) {
    out += "  =";
    for (size_t c = 0; c < 4; ++c)
      out += (mask & (1u << c)) ? fmt::format(" {:>10.6f}", counts[c] / d)
                                : fmt::format(" {:>10}", "-");
  }
  return out + "\n";
}

std::string TraceText(const PixelTrace& t, const Program& program, const Profile& profile,
                      int width, int height) {
  const int d = profile.IsFloat() ? 0 : profile.grid_denominator;
  std::string out =
      fmt::format("trace pixel ({}, {}) of {}x{}: u = {:.6g}, v = {:.6g}; profile {}, ", t.x, t.y,
                  width, height, (t.x + 0.5) / width, (t.y + 0.5) / height, profile.name);
  out += d > 0 ? fmt::format("grid 1/{}, range [{}, {}] counts\n", d, profile.range_min,
                             profile.range_max)
               : std::string("float (values are reals)\n");
  out += fmt::format("    {:<22} {:>9} {:>9} {:>9} {:>9}{}\n", "", "r", "g", "b", "a",
                     d > 0 ? "  = reals (count / " + std::to_string(d) + ")" : "");
  if (!t.covered) out += "  pixel not covered: r0 is the background\n";
  for (const TraceStage& s : t.stages) {
    for (const TraceInstruction& ins : s.instructions) {
      out += fmt::format("  stage {}: {}\n", s.stage, ins.text);
      for (const TraceSource& src : ins.sources) {
        out += Row(src.text, src.raw, d);
        out += Row("  after modifiers", src.modified, d);
      }
      // Texture addressing runs in float on reals (docs/hardware.md 7.1): printed as is.
      for (const TraceValue& a : ins.address) out += Row(a.name + " (float)", a.value, 0);
      if (ins.killed) out += "    texkill: pixel discarded\n";
      out += Row("exact result", ins.exact, d);
      const Instruction& asm_ins = program.instructions[static_cast<size_t>(ins.instruction)];
      std::string dst = asm_ins.dst ? RegisterName(asm_ins.dst->reg) : std::string("(none)");
      out += Row(fmt::format("-> {}.{}", dst, MaskLetters(ins.written)), ins.result, d,
                 ins.written != 0 ? ins.written : uint8_t{kMaskAll});
      if (ins.saturated || ins.clipped)
        out += fmt::format("    {:<22} saturated: {}  clipped: {}\n", "",
                           ins.saturated ? MaskLetters(ins.saturated) : "-",
                           ins.clipped ? MaskLetters(ins.clipped) : "-");
    }
  }
  if (t.killed) out += "  pixel killed by texkill\n";
  out += Row("final r0", t.final_counts, d);
  out += fmt::format("    {:<22} {:>9} {:>9} {:>9} {:>9}\n", "8-bit target", t.final_8bit[0],
                     t.final_8bit[1], t.final_8bit[2], t.final_8bit[3]);
  return out;
}

// ---------------------------------------------------------------------------------------------

// The `--json` summary of a run.
json SummaryJson(const RunOptions& o, const Program& program, const Profile& profile,
                 const Plan& plan, const RunResult& run, const Diagnostics& warnings) {
  json stages = json::array();
  for (const StageResult& s : run.stages) {
    json text_lines = json::array();
    for (int i : s.instructions)
      text_lines.push_back(program.instructions[static_cast<size_t>(i)].text);
    json row{{"stage", s.stage}, {"instructions", s.instructions}, {"text", text_lines}};
    row.update(CountsJson(s.counts));
    stages.push_back(row);
  }
  int64_t killed = 0;
  for (uint8_t k : run.killed) killed += k ? 1 : 0;
  json warning_list = json::array();
  for (const Diagnostic& d : warnings) warning_list.push_back(FormatDiagnostic(d));
  json summary{
      {"shader", o.shader},
      {"version", VersionText(program.version)},
      {"profile", profile.name},
      {"grid_denominator", profile.IsFloat() ? 0 : profile.grid_denominator},
      {"engine", EngineName(o.engine)},
      // The GL backend matters only to the GL engines.
      {"backend", o.engine == Engine::kReference ? json(nullptr) : json(BackendName(o.backend))},
      {"width", run.width},
      {"height", run.height},
      {"size", fmt::format("{}x{}", run.width, run.height)},
      {"stages_planned", plan.stages.size()},
      {"stages_run", run.stages.size()},
      // The fused engine runs every planned stage in one pass and reports no stage by itself.
      {"fused_pass", o.engine == Engine::kFused},
      {"stages", stages},
      {"totals", CountsJson(run.totals)},
      {"killed_pixels", killed},
      {"output", o.output.empty() ? json(nullptr) : json(o.output)},
      {"dump", o.dump.empty() ? json(nullptr) : json(o.dump)},
      {"warnings", warning_list}};
  return summary;
}

int RunCommand(const RunFlags& flags) {
  RunOptions o;
  std::string error = ParseRunFlags(flags, &o);
  if (!error.empty()) return UsageError(error);

  // A named profile is a flag value: check it before the shader (usage errors come first).
  std::optional<Profile> profile;
  if (!o.profile.empty()) {
    Diagnostics pd;
    profile = ResolveProfile(o.profile, &pd);
    if (!profile) {
      // One line, as `ps1x check` reports an unusable profile.
      std::string why = pd.empty()           ? fmt::format("cannot use '{}'", o.profile)
                        : pd[0].file.empty() ? pd[0].message
                                             : FormatDiagnostic(pd[0]);
      return UsageError("--profile: " + why);
    }
  }

  std::string text, reason;
  if (!ReadFileLimited(o.shader, kMaxShaderBytes, &text, &reason)) return UsageError(reason);
  ParseResult parsed = Parse(text, o.shader);
  if (!parsed.program || HasErrors(parsed.diagnostics)) {
    for (const Diagnostic& d : parsed.diagnostics)
      // P000: the text is not a shader (binary, not UTF-8): do not echo its bytes.
      fmt::print(stderr, "{}\n",
                 d.code == "P000" ? FormatDiagnostic(d) : FormatDiagnostic(d, text));
    return kExitCheckFailed;
  }
  const Program& program = *parsed.program;
  if (!profile) profile = DefaultProfileFor(program.version.Number());

  ValidationResult validation = Validate(program, &*profile);
  Diagnostics warnings;
  for (const Diagnostic& d : parsed.diagnostics) {
    if (!o.json) fmt::print(stderr, "{}\n", FormatDiagnostic(d, text));
    warnings.push_back(d);
  }
  for (const Diagnostic& d : validation.diagnostics) {
    if (d.severity == Severity::kError || !o.json)
      fmt::print(stderr, "{}\n", FormatDiagnostic(d, text));
    if (d.severity != Severity::kError) warnings.push_back(d);
  }
  if (!validation.valid()) return kExitCheckFailed;

  // -o and --dump appear together or not at all; the dump folder is claimed now, atomically.
  OutputBatch outputs;
  std::string dump_dir;
  if (!o.dump.empty()) {
    if (std::string why = outputs.AddDirectory(o.dump, o.force, &dump_dir); !why.empty())
      return UsageError("--dump: " + why);
  }

  const Plan plan = MakePlan(program);
  unsigned color_mask = 0, texcoord_mask = 0;
  PlaneMasks(program, &color_mask, &texcoord_mask);
  if (std::string why = CheckMemory(o, program, plan, *profile, color_mask, texcoord_mask);
      !why.empty())
    return UsageError(why);
  FillPixelInputs(o, color_mask, texcoord_mask, &o.inputs.pixels);

  std::optional<engine::RunOutput> out = RunEngine(o, program, plan, *profile, &reason);
  if (!out) return UsageError(fmt::format("--engine {}: {}", EngineName(o.engine), reason));
  for (const Diagnostic& d : out->diagnostics) {
    if (!o.json) fmt::print(stderr, "{}\n", FormatDiagnostic(d, text));
    warnings.push_back(d);
  }
  const RunResult& run = out->result;

  if (!o.output.empty()) {
    std::string why = outputs.Add(o.output, [&](const std::string& file) {
      return WriteOutput(file, o.output, run, *profile);
    });
    if (!why.empty()) return UsageError(fmt::format("-o: {}", why));  // names the file
  }
  json manifest;
  if (!o.dump.empty()) {
    engine::DumpRequest dump;
    dump.program = &program;
    dump.profile = &*profile;
    dump.run = &run;
    dump.extra = {{"shader", o.shader},
                  {"engine", EngineName(o.engine)},
                  {"backend", BackendName(o.backend)}};
    std::string why = engine::WriteDump(dump_dir, dump, &manifest);
    if (!why.empty()) return UsageError(fmt::format("--dump: {}", why));
  }
  if (std::string why = outputs.Commit(); !why.empty()) return UsageError(why);

  if (o.json) {
    json summary = SummaryJson(o, program, *profile, plan, run, warnings);
    if (out->trace) summary["trace"] = TraceJson(*out->trace, run.grid_denominator);
    fmt::print("{}\n", summary.dump(2));
    return kExitOk;
  }
  if (out->trace)
    fmt::print("{}", TraceText(*out->trace, program, *profile, run.width, run.height));
  const std::string ran =
      o.engine == Engine::kFused
          ? fmt::format("one fused pass of {} stages", plan.stages.size())
          : fmt::format("{} of {} stages run", run.stages.size(), plan.stages.size());
  fmt::print("{}: {} on {} ({}), {}x{}: {}, {} clipped, {} saturated{}{}\n", o.shader,
             VersionText(program.version), profile->name, EngineName(o.engine), run.width,
             run.height, ran, Sum(run.totals.clipped), Sum(run.totals.saturated),
             o.output.empty() ? "" : "; wrote " + o.output,
             o.dump.empty() ? "" : "; dumped to " + o.dump);
  return kExitOk;
}

}  // namespace

void RegisterRunCommand(CLI::App& app, CliState& state) {
  auto* cmd = app.add_subcommand(
      "run", "Run one shader on a full-screen quad (inputs: README \"ps1x run\")");
  auto flags = std::make_shared<RunFlags>();
  AddRunFlags(cmd, flags.get());
  cmd->callback([&state, flags] { state.exit_code = RunCommand(*flags); });
}

}  // namespace ps1x::cli
