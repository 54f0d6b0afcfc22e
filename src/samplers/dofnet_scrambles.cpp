// dofnet's chosen scrambles (samplers/dofnet.h): for 2^m points, one Owen scramble of the
// designed matrices, XORed afresh per realization (randomize=owen-xor). Each is the realization
// seed whose scramble `scripts/scramble_choice.py --candidates 2048 --n 256,512,1024` chose
// among 2048 Owen realizations of dofnet (seed 1, sets 0..2047) by exact digital-shift variance:
// no term outside the wedge above 1.1x Owen's, the smooth XY / UV terms at most 0.75x, and the
// least geometric mean over the in-wedge stand-ins among those (docs/scramble-choice.md, where
// the battery's fresh trials judge them). The seeds mean nothing without the matrices they were
// chosen on: dofnet uses them only with its designed tables (matrices=auto or designed).
#include <map>

#include "samplers/dofnet.h"

namespace anisamp {

namespace {

const std::map<int, uint64_t>& chosenScrambles() {
  static const std::map<int, uint64_t> seeds = {
      {8, 1330357140391518221ull},    // N = 256: in-wedge stand-ins 0.667x Owen's
      {9, 6820246740859074888ull},    // N = 512: 0.744x
      {10, 12137101930569377429ull},  // N = 1024: 0.706x
  };
  return seeds;
}

}  // namespace

bool chosenDofNetScramble(int m, uint64_t& seed) {
  const auto it = chosenScrambles().find(m);
  if (it == chosenScrambles().end()) return false;
  seed = it->second;
  return true;
}

std::vector<int> chosenDofNetScrambleSizes() {
  std::vector<int> sizes;
  for (const auto& entry : chosenScrambles()) sizes.push_back(entry.first);
  return sizes;
}

}  // namespace anisamp
