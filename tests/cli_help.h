// The CLI's help texts, read as data: every subcommand's options with their names, shown defaults
// and descriptions (tests that audit the command line as a whole: test_cli_flags.cpp, and the
// numeric-flag sweep's coverage, CliFlags.NumericFlagSweepCoversEveryNumericFlag).
#pragma once
#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.h"

namespace anisamp {
namespace test {

struct Option {
  std::vector<std::string> names;  // "-n", "--points", ...
  std::string shownDefault;        // the text after "=" in the help, if any
  std::string description;
};

// The lines of the help text's section that starts with the line `heading` ("Options:",
// "Subcommands:"): up to the next line that is not indented.
inline std::vector<std::string> sectionLines(const std::string& help, const std::string& heading) {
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
inline std::vector<std::string> subcommandsIn(const std::string& help) {
  std::vector<std::string> names;
  for (const std::string& line : sectionLines(help, "Subcommands:")) {
    std::smatch m;
    if (std::regex_match(line, m, std::regex(R"(  ([a-z][a-z-]*)\s+.*)"))) names.push_back(m[1]);
  }
  return names;
}

// Options of a help text: lines "  -n,--points UINT:... =DEFAULT  description" and their
// continuation lines (indented further, no leading dash).
inline std::vector<Option> optionsIn(const std::string& help) {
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
inline std::map<std::string, std::string> everyHelp() {
  std::map<std::string, std::string> helps;
  const std::string scene = std::string(ANISAMP_SOURCE_DIR) + "/scenes/dof-occluder.json";
  std::string top;
  EXPECT_EQ(0, runAnisamp("--help", &top));
  for (const std::string& c : subcommandsIn(top)) {
    const std::string path = c == "scene" ? "scene " + scene : c;
    std::string help;
    EXPECT_EQ(0, runAnisamp(path + " --help", &help)) << path;
    helps[c] = help;
    for (const std::string& sub : subcommandsIn(help)) {
      std::string subHelp;
      EXPECT_EQ(0, runAnisamp(path + " " + sub + " --help", &subHelp)) << path << " " << sub;
      helps[c + " " + sub] = subHelp;
    }
  }
  return helps;
}

}  // namespace test
}  // namespace anisamp
