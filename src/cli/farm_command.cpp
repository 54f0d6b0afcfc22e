// anisamp merge SHARD... -o TABLE
// anisamp farm init DIR --shards S -- sample|optimize ARGS...   (ARGS include -m SETS)
// anisamp farm run DIR --shard K         (what each GNU parallel job or Slurm array task runs)
// anisamp farm status DIR [--json]
// anisamp farm slurm DIR [--time T] [--cpus-per-task C] [--mem M] [--partition P] [-o FILE]
// anisamp farm merge DIR -o TABLE
// A farm directory holds farm.json (the command, shards S, sets M) and shard K's points
// shard-K.npy with its manifest (io/shard_manifest.h); docs/farms.md has the recipes.
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <nlohmann/json.hpp>
#include <filesystem>
#include <sstream>
#include <sys/stat.h>

#include "cli/commands.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/checksum.h"

namespace anisamp {

namespace {

constexpr int kFarmFormatVersion = 1;

struct Farm {
  std::string dir;
  std::size_t shards = 0, setsTotal = 0;
  std::vector<std::string> command;  // subcommand and its arguments, without -o and --shard
  std::string workingDirectory;      // where relative paths in the command are read
  std::string shardPoints(std::size_t k) const {
    char name[48];
    std::snprintf(name, sizeof name, "/shard-%05zu.npy", k);
    return dir + name;
  }
};

bool fileExists(const std::string& path) { return std::filesystem::exists(path); }

std::string absolutePath(const std::string& path) {
  char buffer[PATH_MAX];
  if (!::realpath(path.c_str(), buffer)) throw InputError(path + ": cannot resolve the path");
  return buffer;
}

// The value of -m/--sets in a command line (the farm's table size).
std::size_t setsOf(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string value;
    if ((args[i] == "-m" || args[i] == "--sets") && i + 1 < args.size()) value = args[i + 1];
    else if (args[i].rfind("--sets=", 0) == 0) value = args[i].substr(7);
    else if (args[i].rfind("-m", 0) == 0 && args[i].size() > 2) value = args[i].substr(2);
    else continue;
    std::size_t m = 0;
    if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos || value.size() > 9 ||
        (m = std::stoul(value)) == 0)
      throw InputError("farm: -m " + value + ": the number of sets must be a positive integer");
    return m;
  }
  throw InputError("farm: the command must give -m SETS (the table's number of sets, split over the shards)");
}

Farm loadFarm(const std::string& dir) {
  const std::string path = dir + "/farm.json";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(readWholeFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not a farm file (" + e.what() + ")");
  }
  Farm f;
  f.dir = dir;
  try {
    if (j.at("format") != "anisamp-farm") throw InputError(path + ": key 'format' is not \"anisamp-farm\"");
    if (j.at("format_version") != kFarmFormatVersion) throw InputError(path + ": key 'format_version' is not 1");
    f.shards = j.at("shards").get<std::size_t>();
    f.setsTotal = j.at("sets_total").get<std::size_t>();
    f.command = j.at("command").get<std::vector<std::string>>();
    f.workingDirectory = j.value("working_directory", std::string());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": a key is missing or has the wrong type (" + e.what() + ")");
  }
  if (f.shards == 0 || f.shards > f.setsTotal || f.command.empty())
    throw InputError(path + ": keys 'shards' (" + std::to_string(f.shards) + ") and 'sets_total' (" +
                     std::to_string(f.setsTotal) + ") need 1 <= shards <= sets_total, and 'command' a command");
  return f;
}

enum class ShardState { Done, Running, Started, Missing };

ShardState stateOf(const Farm& f, std::size_t k, std::string* detail) {
  const std::string points = f.shardPoints(k), manifest = manifestPathFor(points), checkpoint = points + ".ckpt";
  if (fileExists(manifest)) {
    try {
      const ShardManifest m = readShardManifest(manifest);
      const SetRange r = parseShard(std::to_string(k) + "/" + std::to_string(f.shards), f.setsTotal);
      if (m.first == r.first && m.count == r.count && fileExists(points) && sha256OfFile(points) == m.fileSha256)
        return ShardState::Done;
      *detail = "manifest does not match its points or its range";
    } catch (const InputError& e) {
      *detail = e.what();
    }
  }
  bool alive = false;
  const std::string running = shardRunState(points, &alive);
  if (alive) {
    *detail = running;
    return ShardState::Running;
  }
  struct stat st;
  if (::stat(checkpoint.c_str(), &st) == 0) {
    *detail = "interrupted, resumable: checkpoint written " + std::to_string(long(std::time(nullptr) - st.st_mtime)) +
              " s ago" + (running.empty() ? "" : "; " + running);
    return ShardState::Started;
  }
  if (!running.empty()) *detail = running;
  return ShardState::Missing;
}

void writeMerged(const MergedTable& merged, const PointOutputOptions& out) {
  const std::size_t slash = out.path.rfind('/');
  if (slash != std::string::npos) ensureDirectory(out.path.substr(0, slash));
  const std::string bytes = formatPointSet(out.path, merged.points, out.write);
  writeFileAtomically(out.path, bytes);
  ShardManifest m = merged.manifest;
  m.pointsFile = out.path.substr(slash == std::string::npos ? 0 : slash + 1);
  m.fileSha256 = sha256Hex(bytes.data(), bytes.size());
  writeShardManifest(manifestPathFor(out.path), m);
  std::cerr << "anisamp: merged " << merged.points.describe() << " (every set checked against its checksum) into "
            << out.path << " and " << manifestPathFor(out.path) << "\n";
}

}  // namespace

void addMergeCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> shards;
    PointOutputOptions out;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("merge", "assemble farm shards into one table, in set order, verified");
  cmd->add_option("shards", a->shards, "shard points files or their .manifest.json")->required();
  addPointOutputOptions(*cmd, a->out);
  cmd->callback([a] {
    if (a->out.path.empty()) throw InputError("merge: give the table's -o FILE");
    writeMerged(mergeShards(a->shards), a->out);
  });
}

void addFarmCommand(CLI::App& app) {
  struct Args {
    std::string dir, time = "04:00:00", mem = "4G", partition, script;
    std::size_t shards = 0, shard = 0;
    int cpus = 2;
    bool json = false, force = false;
    PointOutputOptions out;
    std::vector<std::string> command;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("farm", "run sample or optimize as shards over processes and machines");
  cmd->require_subcommand(1);
  CLI::App* init = cmd->add_subcommand("init", "create a farm: DIR --shards S -- sample|optimize ARGS (with -m SETS)");
  init->add_option("dir", a->dir, "farm directory")->required();
  init->add_option("--shards", a->shards, "number of shards S")->required();
  init->add_flag("--force", a->force, "replace an existing farm.json of another command");
  init->add_option("command", a->command, "after --: sample ... or optimize ... with -m SETS")->expected(-1);
  CLI::App* run = cmd->add_subcommand("run", "run one shard (what a GNU parallel job or a Slurm array task runs)");
  run->add_option("dir", a->dir, "farm directory")->required();
  run->add_option("--shard", a->shard, "shard K, 0 <= K < S")->required();
  CLI::App* status = cmd->add_subcommand("status", "list done, running, interrupted and missing shards");
  status->add_option("dir", a->dir, "farm directory")->required();
  status->add_flag("--json", a->json, "JSON on standard output");
  CLI::App* slurm = cmd->add_subcommand("slurm", "write an sbatch job-array script whose array index selects the shard");
  slurm->add_option("dir", a->dir, "farm directory")->required();
  slurm->add_option("--time", a->time, "wall time per task (Slurm --time)")->capture_default_str();
  slurm->add_option("--cpus-per-task", a->cpus, "cores per task (also OMP_NUM_THREADS)")->capture_default_str();
  slurm->add_option("--mem", a->mem, "memory per task (Slurm --mem)")->capture_default_str();
  slurm->add_option("--partition", a->partition, "Slurm partition");
  slurm->add_option("-o,--output", a->script, "script path (default DIR/farm.sbatch)");
  CLI::App* merge = cmd->add_subcommand("merge", "merge the farm's shards into one table (refuses missing shards)");
  merge->add_option("dir", a->dir, "farm directory")->required();
  addPointOutputOptions(*merge, a->out);

  init->callback([a] {
    std::vector<std::string> command = a->command;
    if (command.empty() || (command[0] != "sample" && command[0] != "optimize"))
      throw InputError("farm init: give the command after --: sample ... or optimize ... (with -m SETS)");
    for (const auto& arg : command)
      for (const char* banned : {"-o", "--output", "--shard", "--set-range", "--resume", "--checkpoint"})
        if (arg == banned || arg.rfind(std::string(banned) + "=", 0) == 0)
          throw InputError(std::string("farm init: leave ") + banned + " out of the command; the farm sets it per shard");
    const std::size_t sets = setsOf(command);
    if (a->shards == 0 || a->shards > sets)
      throw InputError("farm init: --shards " + std::to_string(a->shards) + " must be between 1 and the " +
                       std::to_string(sets) + " sets of -m");
    ensureDirectory(a->dir);
    // Relative paths in the command (a target file, an init file) are read from the directory
    // the farm was created in; `farm run` works there.
    const nlohmann::json j = {{"format", "anisamp-farm"}, {"format_version", kFarmFormatVersion},
                              {"shards", a->shards},      {"sets_total", sets},
                              {"command", command},       {"working_directory", absolutePath(".")},
                              {"anisamp_version", ANISAMP_VERSION}};
    const std::string path = a->dir + "/farm.json";
    if (fileExists(path) && !a->force) {
      const Farm old = loadFarm(a->dir);
      if (old.command != command || old.shards != a->shards)
        throw InputError(path + ": the directory holds a farm of another command or shard count; use another "
                         "directory, or --force to replace it (its shards stay and will not merge)");
    }
    writeFileAtomically(path, j.dump(1) + "\n");
    std::cerr << "anisamp: farm of " << sets << " sets in " << a->shards << " shards written to " << path
              << "; run each shard with: anisamp farm run " << a->dir << " --shard K (K = 0.." << a->shards - 1 << ")\n";
  });
  run->callback([a] {
    Farm f = loadFarm(a->dir);
    f.dir = absolutePath(a->dir);
    if (!f.workingDirectory.empty() && ::chdir(f.workingDirectory.c_str()) != 0)
      throw InputError(a->dir + "/farm.json: its working directory " + f.workingDirectory +
                       " does not exist here (relative paths in the command are read there)");
    if (a->shard >= f.shards)
      throw InputError("farm run --shard " + std::to_string(a->shard) + ": the farm has shards 0.." +
                       std::to_string(f.shards - 1));
    std::vector<std::string> args = {"anisamp"};
    args.insert(args.end(), f.command.begin(), f.command.end());
    for (const std::string& extra : {std::string("--shard"), std::to_string(a->shard) + "/" + std::to_string(f.shards),
                                     std::string("-o"), f.shardPoints(a->shard)})
      args.push_back(extra);
    if (f.command[0] == "optimize") args.push_back("-q");  // a log per shard, not a progress bar
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    std::cerr << "anisamp: farm " << a->dir << " shard " << a->shard << "/" << f.shards << ":";
    for (std::size_t i = 1; i < args.size(); ++i) std::cerr << " " << args[i];
    std::cerr << "\n";
    std::cerr.flush();
    std::cout.flush();
    ::execv("/proc/self/exe", argv.data());  // the same binary runs the shard's command
    throw InputError("farm run: cannot run /proc/self/exe");
  });
  status->callback([a] {
    const Farm f = loadFarm(a->dir);
    std::size_t counts[4] = {0, 0, 0, 0};
    nlohmann::json rows = nlohmann::json::array();
    std::ostringstream table;
    table << "| shard | sets | state | detail |\n|---|---|---|---|\n";
    for (std::size_t k = 0; k < f.shards; ++k) {
      std::string detail;
      const ShardState s = stateOf(f, k, &detail);
      counts[int(s)]++;
      const SetRange r = parseShard(std::to_string(k) + "/" + std::to_string(f.shards), f.setsTotal);
      const char* name = s == ShardState::Done      ? "done"
                         : s == ShardState::Running ? "running"
                         : s == ShardState::Started ? "interrupted"
                                                    : "missing";
      rows.push_back({{"shard", k}, {"first", r.first}, {"count", r.count}, {"state", name}, {"detail", detail}});
      table << "| " << k << " | " << r.first << ".." << r.first + r.count - 1 << " | " << name << " | " << detail << " |\n";
    }
    if (a->json)
      std::cout << nlohmann::json({{"shards", rows}, {"done", counts[0]}, {"running", counts[1]},
                                   {"interrupted", counts[2]}, {"missing", counts[3]}})
                       .dump(1)
                << "\n";
    else
      std::cout << table.str() << "done " << counts[0] << ", running " << counts[1] << ", interrupted " << counts[2]
                << " (resumable: run them again), missing " << counts[3] << ", of " << f.shards << " shards\n";
  });
  slurm->callback([a] {
    const Farm f = loadFarm(a->dir);
    const std::string dir = absolutePath(a->dir), exe = absolutePath("/proc/self/exe");
    const std::string script = a->script.empty() ? a->dir + "/farm.sbatch" : a->script;
    std::ostringstream s;
    s << "#!/bin/bash\n"
      << "# Slurm job array for the anisamp farm " << dir << " (" << f.setsTotal << " sets in " << f.shards
      << " shards), written by `anisamp farm slurm`.\n"
      << "# Submit: sbatch " << script << "    Progress: anisamp farm status " << dir << "\n"
      << "# Merge when done: anisamp farm merge " << dir << " -o TABLE.npy\n"
      << "#SBATCH --job-name=anisamp-farm\n"
      << "#SBATCH --array=0-" << f.shards - 1 << "\n"
      << "#SBATCH --cpus-per-task=" << a->cpus << "\n"
      << "#SBATCH --time=" << a->time << "\n"
      << "#SBATCH --mem=" << a->mem << "\n";
    if (!a->partition.empty()) s << "#SBATCH --partition=" << a->partition << "\n";
    s << "#SBATCH --output=" << dir << "/slurm-%A_%a.log\n"
      << "# A task killed at its time limit keeps its checkpoint; resubmitting the array resumes it, and\n"
      << "# shards already done are skipped.\n"
      << "set -euo pipefail\n"
      << "export OMP_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-" << a->cpus << "}\"\n"
      << "exec \"" << exe << "\" farm run \"" << dir << "\" --shard \"${SLURM_ARRAY_TASK_ID:?not run as a Slurm array task}\"\n";
    writeFileAtomically(script, s.str());
    ::chmod(script.c_str(), 0755);
    std::cerr << "anisamp: wrote " << script << " (array 0-" << f.shards - 1 << "); submit with: sbatch " << script << "\n";
  });
  merge->callback([a] {
    const Farm f = loadFarm(a->dir);
    if (a->out.path.empty()) throw InputError("farm merge: give the table's -o FILE");
    // A shard without a manifest is not done; mergeShards verifies the others (one read each).
    std::vector<std::string> shards, missing;
    for (std::size_t k = 0; k < f.shards; ++k) {
      if (!fileExists(manifestPathFor(f.shardPoints(k)))) missing.push_back(std::to_string(k));
      shards.push_back(f.shardPoints(k));
    }
    if (!missing.empty()) {
      std::string list;
      for (std::size_t i = 0; i < missing.size() && i < 20; ++i) list += (i ? ", " : "") + missing[i];
      throw InputError("farm merge: " + std::to_string(missing.size()) + " of " + std::to_string(f.shards) +
                       " shards are not done (" + list + (missing.size() > 20 ? ", ..." : "") +
                       "); see anisamp farm status " + a->dir);
    }
    writeMerged(mergeShards(shards), a->out);
  });
}

}  // namespace anisamp
