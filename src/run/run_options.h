// The `ps1x run` input contract as a library: the flag text as CLI11 collects it (RunFlags),
// checked and turned into values (RunOptions) every engine consumes as ShaderInputs. The CLI's
// `ps1x run` and the golden cases' run.args both use it, so a flag means one thing everywhere.
//
// Conventions (documented in README "ps1x run"):
// - Pixel (x, y), x to the right and y down from the top-left, has u = (x+0.5)/W, v = (y+0.5)/H.
// - `--color vN=ORIGIN[:DU:DV]`, `--texcoord tN=ORIGIN[:DU:DV]`: value ORIGIN + u*DU + v*DV.
//   Each vector has 1 to 4 comma-separated numbers; missing ORIGIN components are x=y=z=0, w=1
//   (so `v0=1,0,0` is opaque red and `t0=0.5,0.5` is (0.5,0.5,0,1)); missing DU/DV components are
//   0.
// - Defaults: tN = (u, v, 0, 1); v0 = v1 = (1,1,1,1) (D3D's missing diffuse colour); constants 0.
// - `--const cN=r,g,b,a` takes exactly 4 numbers and overrides the shader's `def` of cN.
// - Default size 256x256: with the default texcoords a 256x256 procedural texture is sampled one
//   texel per pixel. Each side 1..8192.
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/inputs.h"
#include "common/run_kinds.h"

namespace ps1x::run {

constexpr int kDefaultRunSize = 256;
constexpr int kMaxRunSize = 8192;

// The flags exactly as typed (each repeatable flag keeps every occurrence, in order).
struct RunFlags {
  std::string shader;
  std::string profile;  // empty: the default profile of the shader's version
  std::string size;     // empty: 256x256
  std::string engine = "reference";
  std::vector<std::string> constants, colors, texcoords, textures, formats, samplers, bumpenvs,
      projected;
  std::string output;
  std::string trace;
  bool json = false;
  std::string backend = "osmesa";
  std::string dump;
  bool force = false;
};

struct RunOptions {
  std::string shader;
  std::string profile;
  int width = kDefaultRunSize, height = kDefaultRunSize;
  Engine engine = Engine::kReference;
  Backend backend = Backend::kOsMesa;
  std::array<AffineInput, kMaxColors> colors;            // v0, v1
  std::array<AffineInput, kMaxTextureStages> texcoords;  // t0..t5
  // Constants, constant_set, and every stage's binding, sampler and bump matrix; `pixels` is
  // left empty (FillPixelInputs fills it once the shader says which planes it reads).
  ShaderInputs inputs;
  std::string output;  // empty: no image written
  std::optional<std::pair<int, int>> trace;
  bool json = false;
  std::string dump;
  bool force = false;
};

// Adds every `ps1x run` flag to `cmd`, storing the text into `flags`.
void AddRunFlags(CLI::App* cmd, RunFlags* flags);

// Checks every flag and builds the options: textures are created (procedural) or read
// (image/image_io.h ReadTexture) here, so a bad file is reported before anything runs.
// Returns an empty string on success, else one line naming the flag, what was expected and what
// was found: "--const: expected cN=r,g,b,a with N in 0..7, found 'c9=1'".
[[nodiscard]] std::string ParseRunFlags(const RunFlags& flags, RunOptions* out);

// Fills `pixels` at the options' size with the planes selected by the masks (bit i = v#i / t#i);
// the other planes stay empty, which keeps 8192x8192 runs of small shaders within memory.
void FillPixelInputs(const RunOptions& options, unsigned color_mask, unsigned texcoord_mask,
                     PixelInputs* pixels);

}  // namespace ps1x::run
