// The command line as a whole: one spelling per concept across every subcommand (#14 item 6),
// read from the help every subcommand prints, so a new subcommand is audited without listing it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_help.h"
#include "numeric_flag_sweep.h"
#include "test_util.h"

namespace anisamp {
namespace {

using test::everyHelp;
using test::Option;
using test::optionsIn;

// A short flag means one long flag everywhere (-o is --output in every subcommand, -n --points,
// ...), `-n` is the number of points wherever it exists, and no subcommand spells a concept two
// ways as separate options (--points beside --count, --output beside --out, ...).
TEST(CliFlags, OneSpellingPerConceptAcrossSubcommands) {
  const auto helps = everyHelp();
  ASSERT_GE(helps.size(), 15u) << "too few subcommands found: the help format changed?";
  std::map<std::string, std::set<std::string>> longOfShort;  // "-o" -> {"--output"}
  std::map<std::string, std::set<std::string>> whereShort;
  const std::vector<std::set<std::string>> synonyms = {
      {"--points", "--count", "--num-points", "--npoints"}, {"--output", "--out", "--output-file"},
      {"--seed", "--rng-seed", "--random-seed"},          {"--sets", "--realizations", "--num-sets"},
      {"--dims", "--dim", "--dimension"},                  {"--quiet", "--silent", "--no-progress"},
      {"--trials", "--num-trials", "--repetitions"},      {"--res", "--resolution", "--grid-radius"}};
  for (const auto& [command, help] : helps) {
    const std::vector<Option> options = optionsIn(help);
    std::set<std::string> all;
    for (const Option& o : options) {
      std::string shortName, longName;
      for (const std::string& n : o.names) {
        all.insert(n);
        if (n.size() == 2) shortName = n;
        else if (longName.empty()) longName = n;
      }
      if (!shortName.empty() && shortName != "-h") {
        longOfShort[shortName].insert(longName);
        whereShort[shortName].insert(command);
      }
    }
    for (const auto& group : synonyms) {
      int spelled = 0;
      for (const std::string& s : group) spelled += all.count(s) ? 1 : 0;
      EXPECT_LE(spelled, 1) << command << " spells " << *group.begin() << " more than one way";
    }
  }
  for (const auto& [shortName, longs] : longOfShort) {
    std::string commands;
    for (const auto& c : whereShort[shortName]) commands += " [" + c + "]";
    EXPECT_EQ(longs.size(), 1u) << shortName << " means several long flags across" << commands;
  }
  for (const char* expected : {"-n", "-o", "-s", "-m", "-d", "-q"})
    ASSERT_TRUE(longOfShort.count(expected)) << expected << " not found in any help: the parser missed it";
  EXPECT_EQ(*longOfShort["-n"].begin(), "--points");
  EXPECT_EQ(*longOfShort["-o"].begin(), "--output");
  EXPECT_GE(whereShort["-n"].size(), 6u) << "sample, spectrum, variance, converge, target, evaluate, optimize";
}

// A default the help shows (=X) is not contradicted by the description's own "(default Y)":
// the trap of `variance --help` showing -m = 1 while 16 sets were used.
TEST(CliFlags, HelpDefaultsAreNotContradictedByTheirDescriptions) {
  int shownDefaults = 0;
  for (const auto& [command, help] : everyHelp())
    for (const Option& o : optionsIn(help)) {
      if (o.shownDefault.empty()) continue;
      ++shownDefaults;
      std::smatch m;
      if (std::regex_search(o.description, m, std::regex(R"(\(default:? ([0-9][0-9.e+-]*)[ ,;)])"))) {
        char* end = nullptr;
        const double shown = std::strtod(o.shownDefault.c_str(), &end);
        const bool numeric = end && *end == '\0';
        EXPECT_TRUE(numeric && shown == std::stod(m[1]))
            << command << " " << o.names.back() << " shows =" << o.shownDefault << " but says default " << m[1];
      }
    }
  EXPECT_GE(shownDefaults, 50) << "the parser found too few defaults: the help format changed?";
}

// The sweep is every numeric flag: each option whose help shows a number type (INT, UINT, FLOAT),
// in every subcommand the help lists, has a command in the hardening sweep (numeric_flag_sweep.h)
// that puts VAL in it.
TEST(CliFlags, NumericFlagSweepCoversEveryNumericFlag) {
  const std::string scene = std::string(ANISAMP_SOURCE_DIR) + "/scenes/dof-occluder.json";
  const std::vector<std::string> sweep = test::numericFlagSweep("D", "P", scene);
  const auto helps = test::everyHelp();
  ASSERT_GE(helps.size(), 15u) << "too few subcommands found: the help format changed?";
  int numeric = 0;
  for (const auto& [command, help] : helps) {
    // "scene render" is run as "scene FILE render".
    const std::string prefix =
        command.rfind("scene", 0) == 0 ? "scene " + scene + command.substr(5) + " " : command + " ";
    for (const test::Option& option : test::optionsIn(help)) {
      if (!std::regex_search(option.description, std::regex(R"(^\s*(INT|UINT|FLOAT)\b)"))) continue;
      ++numeric;
      bool swept = false;
      for (const std::string& c : sweep) {
        if (c.rfind(prefix, 0) != 0) continue;
        for (const std::string& name : option.names)
          swept = swept || std::regex_search(c, std::regex("(^| )" + name + " [^ ]*VAL"));
      }
      EXPECT_TRUE(swept) << "anisamp " << command << " " << option.names.back()
                         << ": a numeric flag the sweep does not try";
    }
  }
  EXPECT_GE(numeric, 60) << "too few numeric flags found: the help format changed?";
}

}  // namespace
}  // namespace anisamp
