// Program -> canonical text. Print(Parse(Print(p))) has the same IR as p (round trip). Selectors
// print in their shortest spelling: .wwww and .ww read as .a and print so, .xyzz as .xyz.
#pragma once

#include <string>

#include "asm/program.h"

namespace ps1x {

std::string RegisterName(const Register& r);          // "r0", "t3", "c7", "v1"
std::string MaskSuffix(uint8_t mask);                 // "" for full, ".rgb", ".a", ".rba"
std::string SourceText(const Source& s);              // "-r0_bx2.a"
std::string InstructionText(const Instruction& ins);  // "+mul_x4_sat r0.a, r0.a, r0.a"
std::string Print(const Program& p);                  // whole shader, one instruction a line

}  // namespace ps1x
