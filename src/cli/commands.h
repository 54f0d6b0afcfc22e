// The subcommands of the `anisamp` executable. Each add*Command registers its options and a
// callback with CLI11; callbacks throw InputError for bad input (exit status 2, see main.cpp).
#pragma once
#include <CLI/CLI.hpp>

#include "io/point_io.h"
#include "io/shard_manifest.h"

namespace anisamp {

struct NetDesignOptions;  // optimizers/net_design.h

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
void addMergeCommand(CLI::App& app);
void addFarmCommand(CLI::App& app);
void addGainsCommand(CLI::App& app);
void addDesignNetCommand(CLI::App& app);
void addDesignSeqCommand(CLI::App& app);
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

// A CLI11 check that a number is finite and in [lo, hi] (nan, inf and out-of-range values are
// a command-line error, exit 2, naming the flag).
CLI::Validator finiteIn(double lo, double hi);

// --guard-limit, --improve-limit, --sharpness (design-net, design-seq): the exact-variance score
// of a net design (optimizers/net_design.h scoreNetDesign).
void addNetScoreOptions(CLI::App& cmd, NetDesignOptions& o);

// --battery-trials (evaluate, optimize): trials of the evaluation battery, 0 for none.
void addBatteryOptions(CLI::App& cmd, std::size_t& trials, std::size_t& alignments);

// Farm shards (io/shard_manifest.h): --shard K/S or --set-range A:B of the -m sets.
struct ShardFlags {
  std::string shard, setRange;
  bool active() const { return !shard.empty() || !setRange.empty(); }
};
void addShardFlags(CLI::App& cmd, ShardFlags& f);
// The sets this run makes: the flags' range, or all `total`.
SetRange resolveShard(const ShardFlags& f, std::size_t total);
// A shard's points go to .npy (lossless doubles, so the set checksums verify after reading).
void checkShardOutput(const ShardFlags& f, const std::string& path);

}  // namespace anisamp
