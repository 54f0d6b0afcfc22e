// The subcommands of the `anisamp` executable. Each add*Command registers its options and a
// callback with CLI11; callbacks throw InputError for bad input (exit status 2, see main.cpp).
#pragma once
#include <CLI/CLI.hpp>

#include "io/point_io.h"

namespace anisamp {

void addSampleCommand(CLI::App& app);
void addConvertCommand(CLI::App& app);
void addSpectrumCommand(CLI::App& app);
void addVarianceCommand(CLI::App& app);
void addConvergeCommand(CLI::App& app);
void addTargetCommand(CLI::App& app);
void addCheckCommand(CLI::App& app);
void addEvaluateCommand(CLI::App& app);
void addOptimizeCommand(CLI::App& app);
void addSceneCommand(CLI::App& app);
// Exit status decided by `check` (0 pass, 1 fail); 0 for the other commands.
int checkExitStatus();

// Options shared by every command that writes point sets.
struct PointOutputOptions {
  std::string path;  // empty: .txt on standard output
  WriteOptions write;
};
void addPointOutputOptions(CLI::App& cmd, PointOutputOptions& o);
// --header-type, --header-namespace, --header-array: how a .h output is written.
void addHeaderOptions(CLI::App& cmd, WriteOptions& write);
// Writes to o.path atomically, or as text to standard output; reports on standard error.
void emitPoints(const PointSet& points, const PointOutputOptions& o, const std::string& what);

}  // namespace anisamp
