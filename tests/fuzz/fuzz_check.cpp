// libFuzzer target: any bytes -> Parse -> Validate (every built-in profile) -> MakePlan ->
// Print -> Parse again. Empty, binary, huge or non-UTF-8 input gets a diagnostic, never
// a crash; ASan/UBSan catch memory and undefined-behaviour bugs. Two properties are asserted:
// a printed program parses back to the same IR (round trip), and a valid shader's plan refers
// only to instructions that exist.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "asm/parser.h"
#include "asm/printer.h"
#include "profile/profile.h"
#include "validate/plan.h"
#include "validate/validate.h"

namespace {

[[noreturn]] void Fail(const char* what) {
  __builtin_fprintf(stderr, "ps1x_fuzz_check: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ps1x;
  std::string_view text(reinterpret_cast<const char*>(data), size);
  ParseResult parsed = Parse(text, "fuzz.psh");
  for (const auto& d : parsed.diagnostics) (void)FormatDiagnostic(d, text);
  if (!parsed.program) return 0;
  const Program& program = *parsed.program;
  ValidationResult v = Validate(program, nullptr);
  for (const auto& d : v.diagnostics) (void)FormatDiagnostic(d, text);
  for (const auto& profile : BuiltinProfiles()) (void)Validate(program, &profile);
  if (v.valid()) {
    if (!v.report.plan) Fail("valid shader without a plan");
    for (const auto& st : v.report.plan->stages)
      for (int idx : st.instructions)
        if (idx < 0 || static_cast<size_t>(idx) >= program.instructions.size())
          Fail("plan names an instruction that does not exist");
  }
  // MakePlan must not crash on unvalidated input either (callers are told to validate first,
  // but a crash would still be a bug).
  (void)MakePlan(program);
  std::string printed = Print(program);
  ParseResult again = Parse(printed, "printed.psh");
  if (!again.program) Fail("printed program does not parse");
  if (!SameIr(program, *again.program)) Fail("print/parse round trip changed the IR");
  return 0;
}
