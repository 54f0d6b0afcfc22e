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

#include "test_util.h"

namespace anisamp {
namespace {

struct Option {
  std::vector<std::string> names;  // "-n", "--points", ...
  std::string shownDefault;        // the text after "=" in the help, if any
  std::string description;
};

// The lines of the help text's section that starts with the line `heading` ("Options:",
// "Subcommands:"): up to the next line that is not indented.
std::vector<std::string> sectionLines(const std::string& help, const std::string& heading) {
  std::vector<std::string> lines;
  std::istringstream in(help);
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind(heading, 0) == 0) inside = true;
    else if (inside && !line.empty() && line[0] != ' ') inside = false;
    else if (inside) lines.push_back(line);
  }
  return lines;
}

// Subcommand names listed under "Subcommands:" in a help text.
std::vector<std::string> subcommandsIn(const std::string& help) {
  std::vector<std::string> names;
  for (const std::string& line : sectionLines(help, "Subcommands:")) {
    std::smatch m;
    if (std::regex_match(line, m, std::regex(R"(  ([a-z][a-z-]*)\s+.*)"))) names.push_back(m[1]);
  }
  return names;
}

// Options of a help text: lines "  -n,--points UINT:... =DEFAULT  description" and their
// continuation lines (indented further, no leading dash).
std::vector<Option> optionsIn(const std::string& help) {
  std::vector<Option> options;
  for (const std::string& line : sectionLines(help, "Options:")) {
    std::smatch m;
    if (std::regex_match(line, m, std::regex(R"(  (-[^ ]+)(.*))"))) {
      Option o;
      std::string flags = m[1];
      std::stringstream parts(flags);
      std::string name;
      while (std::getline(parts, name, ',')) o.names.push_back(name);
      const std::string rest = m[2];
      std::smatch d;
      if (std::regex_search(rest, d, std::regex(R"(=([^ ]+))"))) o.shownDefault = d[1];
      o.description = rest;
      options.push_back(o);
    } else if (!options.empty()) {
      options.back().description += " " + line;
    }
  }
  return options;
}

// Every subcommand path ("optimize", "farm init", "scene FILE render") with its help text.
std::map<std::string, std::string> everyHelp() {
  std::map<std::string, std::string> helps;
  const std::string scene = std::string(ANISAMP_SOURCE_DIR) + "/scenes/dof-occluder.json";
  std::string top;
  EXPECT_EQ(0, test::runAnisamp("--help", &top));
  for (const std::string& c : subcommandsIn(top)) {
    const std::string path = c == "scene" ? "scene " + scene : c;
    std::string help;
    EXPECT_EQ(0, test::runAnisamp(path + " --help", &help)) << path;
    helps[c] = help;
    for (const std::string& sub : subcommandsIn(help)) {
      std::string subHelp;
      EXPECT_EQ(0, test::runAnisamp(path + " " + sub + " --help", &subHelp)) << path << " " << sub;
      helps[c + " " + sub] = subHelp;
    }
  }
  return helps;
}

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

}  // namespace
}  // namespace anisamp
